#include "replay_page.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>
#include <vector>

#include "replay_page_template.hpp"  // generated from src/cli/replay.html: kReplayPageTemplate
#include "uavsim/common/atomic_file.hpp"
#include "uavsim/common/errors.hpp"
#include "uavsim/common/text.hpp"

namespace uavsim {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// A node's state on the page (data-state): the codes of the embedded timeline, the names of the page.
enum NodeState : int { kWaiting = 0, kServing = 1, kServed = 2, kFailed = 3, kDead = 4 };

struct Point {
  double x_m = 0.0;
  double y_m = 0.0;
};

double distance_m(Point a, Point b) { return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m); }

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot read it (not a uavsim run's output directory?)");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path.string() + ": cannot read it");
  return text.str();
}

/// One row of trajectory.csv (src/output/outputs.cpp writes it).
struct Leg {
  std::string policy;
  int uav = 0;   ///< 0-based
  int leg = 0;   ///< 1-based, per UAV and round
  int from = 0;  ///< 0: the UAV's base, i + 1: node i
  int node = 0;  ///< 0-based
  Point to;
  double depart_s = 0.0;  ///< from the start of its round (round 0: the evaluation)
  double arrive_s = 0.0;
  double end_s = 0.0;
  double energy_j = 0.0;
  double distance_m = 0.0;
  double revenue = 0.0;
  double uploaded_bytes = 0.0;
  std::string failure;
  int round = 0;
  int battery_swap = 0;
  std::vector<int> in_range;  ///< 0-based nodes collected in range during the hover
  std::size_t line = 0;       ///< in trajectory.csv, for messages
};

std::vector<std::string> split(const std::string& line, char separator) {
  std::vector<std::string> fields;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = line.find(separator, begin);
    fields.push_back(line.substr(begin, end == std::string::npos ? std::string::npos : end - begin));
    if (end == std::string::npos) return fields;
    begin = end + 1;
  }
}

/// The rows of trajectory.csv, checked against the run's node and UAV counts.
class TrajectoryReader {
 public:
  TrajectoryReader(fs::path path, int node_count, int uav_count)
      : path_(std::move(path)), node_count_(node_count), uav_count_(uav_count) {}

  std::vector<Leg> read() {
    std::istringstream in(read_text(path_));
    std::string line;
    if (!std::getline(in, line)) throw InputError(path_.string() + ": empty (not a uavsim trajectory.csv)");
    const std::vector<std::string> header = split(line, ',');
    for (std::size_t i = 0; i < header.size(); ++i) column_[header[i]] = i;
    for (const char* name : {"policy", "leg", "from", "to", "x", "y", "depart_s", "arrive_s", "energy_j",
                             "service_end_s", "distance_m", "revenue", "failure", "round", "battery_swap"}) {
      if (!column_.count(name)) {
        throw InputError(path_.string() + ": no column '" + name + "' (not a uavsim trajectory.csv)");
      }
    }
    std::vector<Leg> legs;
    for (std::size_t number = 2; std::getline(in, line); ++number) {
      line_ = number;
      fields_ = split(line, ',');
      if (fields_.size() != header.size()) {
        fail("has " + std::to_string(fields_.size()) + " fields, the header " + std::to_string(header.size()));
      }
      Leg leg;
      leg.line = number;
      leg.policy = field("policy");
      leg.uav = column_.count("uav") ? integer("uav", 1, uav_count_) - 1 : 0;
      leg.leg = integer("leg", 1, 1 << 30);
      leg.from = integer("from", 0, node_count_);
      leg.node = integer("to", 1, node_count_) - 1;
      leg.to = {number_in("x"), number_in("y")};
      leg.depart_s = number_in("depart_s");
      leg.arrive_s = number_in("arrive_s");
      leg.end_s = number_in("service_end_s");
      if (!(leg.depart_s <= leg.arrive_s && leg.arrive_s <= leg.end_s)) {
        fail("depart_s, arrive_s and service_end_s are not in order");
      }
      leg.energy_j = number_in("energy_j");
      leg.distance_m = number_in("distance_m");
      leg.revenue = number_in("revenue");
      leg.uploaded_bytes = column_.count("uploaded_bytes") ? number_in("uploaded_bytes") : 0.0;
      leg.failure = field("failure");
      leg.round = integer("round", 0, 1 << 30);
      leg.battery_swap = integer("battery_swap", 0, 1);
      if (column_.count("in_range") && !field("in_range").empty()) {
        for (const std::string& item : split(field("in_range"), ' ')) leg.in_range.push_back(parse_int("in_range", item, 1, node_count_) - 1);
      }
      legs.push_back(std::move(leg));
    }
    return legs;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path_.string() + " line " + std::to_string(line_) + ": " + what);
  }
  const std::string& field(const char* name) const { return fields_[column_.at(name)]; }

  int parse_int(const char* name, const std::string& text, int low, int high) const {
    int value = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || ec != std::errc() || end != text.data() + text.size() || value < low || value > high) {
      fail(std::string(name) + " = '" + text + "': not an integer in " + std::to_string(low) + ".." + std::to_string(high));
    }
    return value;
  }
  int integer(const char* name, int low, int high) const { return parse_int(name, field(name), low, high); }

  double number_in(const char* name) const {
    const std::string& text = field(name);
    double value = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
      fail(std::string(name) + " = '" + text + "': not a finite number");
    }
    return value;
  }

  fs::path path_;
  int node_count_;
  int uav_count_;
  std::map<std::string, std::size_t> column_;
  std::vector<std::string> fields_;
  std::size_t line_ = 0;
};

/// What the page needs of summary.json.
struct Summary {
  struct Run {
    std::string policy;
    bool interrupted = false;
    std::map<int, double> round_start_s;        ///< the rounds mode: each round's start
    std::map<int, double> round_home_energy_j;  ///< and its flight home
  };
  std::string scenario;
  bool rounds = false;
  std::vector<Point> nodes;
  std::vector<int> priorities;
  std::vector<Point> bases;  ///< one per UAV
  double range_m = 0.0;
  std::vector<Run> runs;
};

Point point(const json& pair) { return {pair.at(0).get<double>(), pair.at(1).get<double>()}; }

Summary read_summary(const fs::path& path) {
  const std::string text = read_text(path);
  Summary s;
  try {
    const json j = json::parse(text);
    if (!j.is_object() || !j.contains("nodes") || !j.contains("runs")) {
      throw InputError(path.string() + ": no 'nodes' and 'runs' (not a uavsim run's summary.json)");
    }
    s.scenario = j.value("scenario", std::string());
    s.rounds = j.value("mission", std::string("episodes")) == "rounds";
    for (const json& n : j.at("nodes")) {
      s.nodes.push_back({n.at("x_m").get<double>(), n.at("y_m").get<double>()});
      s.priorities.push_back(n.at("priority").get<int>());
    }
    if (j.contains("fleet")) {
      for (const json& b : j.at("fleet").at("bases_m")) s.bases.push_back(point(b));
    } else {
      s.bases.push_back(point(j.at("start_m")));
    }
    if (j.contains("radio")) s.range_m = j.at("radio").value("range_m", 0.0);
    for (const json& r : j.at("runs")) {
      Summary::Run run;
      run.policy = r.at("policy").get<std::string>();
      run.interrupted = r.value("interrupted", false);
      if (r.contains("rounds")) {
        for (const json& round : r.at("rounds")) {
          run.round_start_s[round.at("round").get<int>()] = round.at("start_s").get<double>();
          run.round_home_energy_j[round.at("round").get<int>()] = round.value("home_energy_j", 0.0);
        }
      }
      s.runs.push_back(std::move(run));
    }
  } catch (const json::exception& e) {
    throw InputError(path.string() + ": not a uavsim run's summary.json (" + e.what() + ")");
  }
  if (s.nodes.empty() || s.runs.empty()) {
    throw InputError(path.string() + ": 'nodes' or 'runs' is empty (not a uavsim run's summary.json)");
  }
  if (s.bases.empty()) throw InputError(path.string() + ": 'fleet.bases_m' is empty (not a uavsim run's summary.json)");
  return s;
}

/// The UAV's speed in the run: the legs without a battery swap fly straight at it, so distance over time of
/// any of them (their median, against rounding); NaN if no such leg flew. A swap leg's detour home and its
/// time on the ground are told apart with it.
double flight_speed_mps(const std::vector<const Leg*>& legs) {
  std::vector<double> speeds;
  for (const Leg* leg : legs) {
    if (leg->battery_swap == 0 && leg->distance_m > 0.0 && leg->arrive_s > leg->depart_s) {
      speeds.push_back(leg->distance_m / (leg->arrive_s - leg->depart_s));
    }
  }
  if (speeds.empty()) return std::nan("");
  std::nth_element(speeds.begin(), speeds.begin() + speeds.size() / 2, speeds.end());
  return speeds[speeds.size() / 2];
}

struct NodeEvent {
  double t_s;
  int node;
  int state;
};

/// One policy's timeline: each UAV's keyframes (position linear between them), its legs for the panel, and
/// each node's state changes.
json policy_timeline(const Summary& summary, const Summary::Run& run, std::vector<const Leg*> legs) {
  const int uav_count = static_cast<int>(summary.bases.size());
  const int node_count = static_cast<int>(summary.nodes.size());
  auto start_of = [&run](const Leg& leg) {
    if (leg.round == 0) return 0.0;
    const auto found = run.round_start_s.find(leg.round);
    if (found == run.round_start_s.end()) {
      throw InputError("trajectory.csv line " + std::to_string(leg.line) + ": round " + std::to_string(leg.round) +
                       " of " + leg.policy + " is not in summary.json");
    }
    return found->second;
  };
  const double speed_mps = flight_speed_mps(legs);
  std::stable_sort(legs.begin(), legs.end(), [](const Leg* a, const Leg* b) {
    return std::tie(a->uav, a->round, a->leg) < std::tie(b->uav, b->round, b->leg);
  });

  std::vector<NodeEvent> events;
  // The rounds mode: at each later round's start every node waits again (a dead one stays dead). First, so
  // that a leg's events at the same instant come after.
  json round_starts = json::array();
  for (const auto& [round, start_s] : run.round_start_s) {
    round_starts.push_back(start_s);
    if (round < 2) continue;
    for (int i = 0; i < node_count; ++i) events.push_back({start_s, i, -1});  // -1: waiting unless dead
  }
  json uavs = json::array();
  double duration_s = 0.0;
  std::vector<std::vector<const Leg*>> by_uav(static_cast<std::size_t>(uav_count));
  for (const Leg* leg : legs) by_uav[static_cast<std::size_t>(leg->uav)].push_back(leg);
  for (int k = 0; k < uav_count; ++k) {
    const Point base = summary.bases[static_cast<std::size_t>(k)];
    json path = json::array();
    auto keyframe = [&path, &duration_s](double t_s, Point p) {
      path.push_back(t_s);
      path.push_back(p.x_m);
      path.push_back(p.y_m);
      duration_s = std::max(duration_s, t_s);
    };
    json panel = json::array();
    json homes = json::array();
    keyframe(0.0, base);
    const std::vector<const Leg*>& mine = by_uav[static_cast<std::size_t>(k)];
    for (std::size_t i = 0; i < mine.size(); ++i) {
      const Leg& leg = *mine[i];
      const double offset_s = start_of(leg);
      const double depart_s = offset_s + leg.depart_s;
      const double arrive_s = offset_s + leg.arrive_s;
      const double end_s = offset_s + leg.end_s;
      const Point from = leg.from == 0 ? base : summary.nodes[static_cast<std::size_t>(leg.from - 1)];
      keyframe(depart_s, from);
      if (leg.battery_swap > 0) {
        // Home at the speed, the swap on the ground, then out to the node: without a known speed (no leg
        // flew without a swap), the flight takes the whole leg and the ground time is not shown.
        const double speed = std::isnan(speed_mps) ? leg.distance_m / (arrive_s - depart_s) : speed_mps;
        const double home_s = depart_s + distance_m(from, base) / speed;
        const double out_s = std::max(home_s, arrive_s - distance_m(base, leg.to) / speed);
        keyframe(home_s, base);
        keyframe(out_s, base);
      }
      keyframe(arrive_s, leg.to);
      keyframe(end_s, leg.to);
      const bool last_of_round = i + 1 == mine.size() || mine[i + 1]->round != leg.round;
      if (summary.rounds && leg.round > 0 && last_of_round) {
        // The rounds mode: each round ends with the flight home (no revenue; its energy in summary.json).
        const double home_s = std::isnan(speed_mps) ? end_s : end_s + distance_m(leg.to, base) / speed_mps;
        keyframe(home_s, base);
        const auto energy = run.round_home_energy_j.find(leg.round);
        homes.push_back({home_s, energy == run.round_home_energy_j.end() ? 0.0 : energy->second});
      }
      json in_range = json::array();
      for (int j : leg.in_range) in_range.push_back(j + 1);
      panel.push_back({leg.node + 1, depart_s, arrive_s, end_s, leg.revenue, leg.energy_j, leg.distance_m,
                       leg.battery_swap, leg.failure, in_range, leg.uploaded_bytes});
      events.push_back({arrive_s, leg.node, kServing});
      for (int j : leg.in_range) events.push_back({arrive_s, j, kServing});
      const int outcome = leg.failure.empty() ? kServed : leg.failure == "node-dead" ? kDead : kFailed;
      events.push_back({end_s, leg.node, outcome});
      for (int j : leg.in_range) events.push_back({end_s, j, kServed});
    }
    uavs.push_back({{"path", path}, {"legs", panel}, {"homes", homes}});
  }

  std::stable_sort(events.begin(), events.end(), [](const NodeEvent& a, const NodeEvent& b) { return a.t_s < b.t_s; });
  std::vector<int> state(static_cast<std::size_t>(node_count), kWaiting);
  json states = json::array();
  for (int i = 0; i < node_count; ++i) states.push_back(json::array());
  for (const NodeEvent& e : events) {
    int& now = state[static_cast<std::size_t>(e.node)];
    const int next = e.state == -1 ? (now == kDead ? kDead : kWaiting) : e.state;
    if (next == now) continue;
    now = next;
    states[static_cast<std::size_t>(e.node)].push_back(e.t_s);
    states[static_cast<std::size_t>(e.node)].push_back(next);
    duration_s = std::max(duration_s, e.t_s);
  }
  return {{"policy", run.policy},
          {"interrupted", run.interrupted},
          {"speed_mps", std::isnan(speed_mps) ? json() : json(speed_mps)},
          {"duration_s", duration_s},
          {"round_starts_s", round_starts},
          {"uavs", uavs},
          {"states", states}};
}

}  // namespace

std::string replay_page(const fs::path& output_dir) {
  if (!fs::is_directory(output_dir)) throw InputError(output_dir.string() + ": no such directory");
  if (!fs::exists(output_dir / "summary.json") || !fs::exists(output_dir / "trajectory.csv")) {
    throw InputError(output_dir.string() + ": no summary.json and trajectory.csv (not a uavsim run's --output directory)");
  }
  const Summary summary = read_summary(output_dir / "summary.json");
  const std::vector<Leg> legs = TrajectoryReader(output_dir / "trajectory.csv", static_cast<int>(summary.nodes.size()),
                                                 static_cast<int>(summary.bases.size())).read();
  json policies = json::array();
  for (const Summary::Run& run : summary.runs) {
    std::vector<const Leg*> mine;
    for (const Leg& leg : legs) {
      if (leg.policy == run.policy) mine.push_back(&leg);
    }
    policies.push_back(policy_timeline(summary, run, mine));
  }
  for (const Leg& leg : legs) {
    const bool known = std::any_of(summary.runs.begin(), summary.runs.end(),
                                   [&leg](const Summary::Run& r) { return r.policy == leg.policy; });
    if (!known) {
      throw InputError((output_dir / "trajectory.csv").string() + " line " + std::to_string(leg.line) + ": policy '" +
                       leg.policy + "' is not in summary.json");
    }
  }
  json nodes = json::array();
  for (std::size_t i = 0; i < summary.nodes.size(); ++i) {
    nodes.push_back({summary.nodes[i].x_m, summary.nodes[i].y_m, summary.priorities[i]});
  }
  json bases = json::array();
  for (const Point& b : summary.bases) bases.push_back({b.x_m, b.y_m});
  const json data = {{"scenario", summary.scenario},
                     {"mission", summary.rounds ? "rounds" : "episodes"},
                     {"source", output_dir.string()},
                     {"range_m", summary.range_m},
                     {"nodes", nodes},
                     {"bases", bases},
                     {"policies", policies}};
  // '<' as \u003c: no "</script>" or "<!--" can end or change the script element holding the data.
  std::string text = data.dump(-1, ' ', false, json::error_handler_t::replace);
  std::string escaped;
  escaped.reserve(text.size());
  for (const char c : text) {
    if (c == '<') {
      escaped += "\\u003c";
    } else {
      escaped += c;
    }
  }
  std::string page = kReplayPageTemplate;
  static const std::string kMarker = "{{replay-data}}";
  const std::size_t at = page.find(kMarker);
  if (at == std::string::npos) throw std::logic_error("the replay page's template has no " + kMarker);
  page.replace(at, kMarker.size(), escaped);
  return page;
}

void write_replay_page(const fs::path& output_dir, const fs::path& html) {
  write_file_atomically(html, replay_page(output_dir));
}

}  // namespace uavsim
