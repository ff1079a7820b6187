#include "uavsim/output/outputs.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "uavsim/output/atomic_file.hpp"

namespace uavsim {

namespace {

/// Shortest text that reads back as the same double; "nan" for NaN.
std::string number(double v) {
  if (std::isnan(v)) return "nan";
  char buffer[32];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, end);
}

template <class Nodes>
std::string order_text(const Nodes& nodes) {
  std::string out;
  for (auto node : nodes) {
    if (!out.empty()) out += ' ';
    out += std::to_string(static_cast<int>(node) + 1);
  }
  return out;
}

nlohmann::json evaluation_json(const Scenario& scenario, const Evaluation& e) {
  nlohmann::json order = nlohmann::json::array();
  for (int node : e.order) order.push_back(node + 1);
  nlohmann::json delays = nlohmann::json::array();
  for (double d : e.service_delay_s) delays.push_back(std::isnan(d) ? nlohmann::json() : nlohmann::json(d));

  // Mean delay per priority class, over the nodes of that class that were served.
  double sum_s[kMaxPriority + 1] = {};
  int count[kMaxPriority + 1] = {};
  for (std::size_t i = 0; i < scenario.nodes.size() && i < e.service_delay_s.size(); ++i) {
    if (std::isnan(e.service_delay_s[i])) continue;
    sum_s[scenario.nodes[i].priority] += e.service_delay_s[i];
    ++count[scenario.nodes[i].priority];
  }
  nlohmann::json by_priority = nlohmann::json::object();
  for (int p = 1; p <= kMaxPriority; ++p) {
    if (count[p] > 0) by_priority[std::to_string(p)] = sum_s[p] / count[p];
  }
  // The failed steps: which node, what failed, when (from the start of the round).
  nlohmann::json failures = nlohmann::json::array();
  for (const LegRecord& leg : e.legs) {
    if (leg.failure == ServiceFailure::none) continue;
    failures.push_back({{"node", leg.node + 1},
                        {"what", failure_name(leg.failure)},
                        {"arrive_s", leg.arrive_s},
                        {"gave_up_s", leg.service_end_s}});
  }
  return {{"order", order},
          {"served", static_cast<int>(e.order.size() - failures.size())},
          {"failures", failures},
          {"revenue", e.totals.revenue},
          {"discounted_return", e.totals.discounted_return},
          {"energy_j", e.totals.energy_j},
          {"distance_m", e.totals.distance_m},
          {"duration_s", e.totals.duration_s},
          {"service_delay_s", delays},
          {"mean_delay_s_by_priority", by_priority}};
}

}  // namespace

std::string summary_json(const Scenario& scenario, const Recorder& recorder) {
  nlohmann::json nodes = nlohmann::json::array();
  for (const NodeSpec& n : scenario.nodes) {
    nodes.push_back({{"x_m", n.position_m.x()}, {"y_m", n.position_m.y()}, {"priority", n.priority}});
  }
  nlohmann::json faults = nlohmann::json::array();
  for (const Fault& f : scenario.faults.faults()) {
    faults.push_back({{"kind", fault_key(f.kind)},
                      {"node", f.node + 1},
                      {"from_s", f.from_s},
                      {"until_s", std::isinf(f.until_s) ? nlohmann::json() : nlohmann::json(f.until_s)}});
  }
  nlohmann::json runs = nlohmann::json::array();
  bool interrupted = false;
  for (const PolicyRecord& record : recorder.policies()) {
    interrupted = interrupted || record.interrupted;
    runs.push_back({{"policy", record.policy},
                    {"interrupted", record.interrupted},
                    {"episodes", record.episodes.size()},
                    {"training",
                     {{"engine", training_engine_name(record.training_engine)},
                      {"wall_s", record.training_wall_s},
                      {"decisions", record.training_decisions}}},
                    {"evaluation", record.interrupted ? nlohmann::json() : evaluation_json(scenario, record.evaluation)}});
  }
  nlohmann::json summary = {{"scenario", scenario.name},
                            {"interrupted", interrupted},
                            {"seed", scenario.seed},
                            {"start_m", {scenario.uav.start_m.x(), scenario.uav.start_m.y()}},
                            {"nodes", nodes},
                            {"weights", {{"w1", scenario.revenue.w1}, {"w2", scenario.revenue.w2}, {"w3", scenario.revenue.w3}}},
                            {"gamma", scenario.training.learning.gamma},
                            {"hover_timeout_s", scenario.uav.hover_timeout_s},
                            {"faults", faults},
                            {"runs", runs}};
  return summary.dump(2) + "\n";
}

std::string episodes_csv(const Recorder& recorder) {
  std::string out = "policy,episode,epsilon,revenue,energy_j,distance_m,duration_s,order,failures\n";
  for (const PolicyRecord& record : recorder.policies()) {
    for (const EpisodeRow& row : record.episodes) {
      out += record.policy + "," + std::to_string(row.episode) + "," + number(row.epsilon) + "," +
             number(row.totals.revenue) + "," + number(row.totals.energy_j) + "," + number(row.totals.distance_m) + "," +
             number(row.totals.duration_s) + "," + order_text(record.order_of(row)) + "," +
             std::to_string(row.totals.failures) + "\n";
    }
  }
  return out;
}

std::string trajectory_csv(const Scenario&, const Recorder& recorder) {
  std::string out = "policy,leg,from,to,x,y,depart_s,arrive_s,energy_j,service_end_s,distance_m,revenue,failure\n";
  for (const PolicyRecord& record : recorder.policies()) {
    for (const LegRecord& leg : record.evaluation.legs) {
      out += record.policy + "," + std::to_string(leg.leg) + "," + std::to_string(leg.from_location) + "," +
             std::to_string(leg.node + 1) + "," + number(leg.to_m.x()) + "," + number(leg.to_m.y()) + "," +
             number(leg.depart_s) + "," + number(leg.arrive_s) + "," + number(leg.energy_j) + "," +
             number(leg.service_end_s) + "," + number(leg.distance_m) + "," + number(leg.revenue) + "," +
             failure_name(leg.failure) + "\n";
    }
  }
  return out;
}

std::string comparison_table(const Scenario& scenario, const Recorder& recorder) {
  std::ostringstream out;
  out << scenario.name << ": " << scenario.nodes.size() << " nodes, seed " << scenario.seed
      << (scenario.training.engine == TrainingEngine::model ? ", learners trained in the model (no SimGrid)" : "") << "\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-12s %8s %12s %12s %10s %10s %10s  %s\n", "policy", "episodes", "revenue",
                "disc_return", "energy_kJ", "distance_m", "duration_s", "order");
  out << line;
  std::string notes;
  for (const PolicyRecord& record : recorder.policies()) {
    if (record.interrupted) {
      std::snprintf(line, sizeof line, "%-12s %8zu  interrupted: no evaluation\n", record.policy.c_str(),
                    record.episodes.size());
      out << line;
      continue;
    }
    for (const LegRecord& leg : record.evaluation.legs) {
      if (leg.failure == ServiceFailure::none) continue;
      std::snprintf(line, sizeof line, "%s: node %d failed (%s), gave up at %.3f s\n", record.policy.c_str(), leg.node + 1,
                    failure_name(leg.failure), leg.service_end_s);
      notes += line;
    }
    const EpisodeTotals& t = record.evaluation.totals;
    std::snprintf(line, sizeof line, "%-12s %8zu %12.1f %12.1f %10.3f %10.1f %10.1f  %s\n", record.policy.c_str(),
                  record.episodes.size(), t.revenue, t.discounted_return, t.energy_j / 1000.0, t.distance_m,
                  t.duration_s, order_text(record.evaluation.order).c_str());
    out << line;
  }
  out << notes;
  return out.str();
}

void write_outputs(const std::filesystem::path& dir, const Scenario& scenario, const Recorder& recorder) {
  // Everything is formatted before the first file is written, so a failure leaves nothing behind.
  const std::string summary = summary_json(scenario, recorder);
  const std::string episodes = episodes_csv(recorder);
  const std::string trajectory = trajectory_csv(scenario, recorder);
  std::filesystem::create_directories(dir);
  write_file_atomically(dir / "episodes.csv", episodes);
  write_file_atomically(dir / "trajectory.csv", trajectory);
  write_file_atomically(dir / "summary.json", summary);
}

}  // namespace uavsim
