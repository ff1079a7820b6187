#include "uavsim/output/outputs.hpp"

#include "uavsim/model/random_channel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "uavsim/common/atomic_file.hpp"
#include "uavsim/common/text.hpp"
#include "uavsim/persistence/policy_file.hpp"
#include "uavsim/run/mission_totals.hpp"

namespace uavsim {

namespace {

template <class Nodes>
std::string order_text(const Nodes& nodes) {
  std::string out;
  for (auto node : nodes) {
    if (!out.empty()) out += ' ';
    out += std::to_string(static_cast<int>(node) + 1);
  }
  return out;
}

/// The service order for the stdout table: whole up to 24 nodes, else its first 20 and how many more (the
/// files hold it whole).
std::string table_order_text(const std::vector<int>& order) {
  constexpr std::size_t kWhole = 24;
  constexpr std::size_t kShown = 20;
  if (order.size() <= kWhole) return order_text(order);
  return order_text(std::vector<int>(order.begin(), order.begin() + kShown)) + " ... (" +
         std::to_string(order.size() - kShown) + " more)";
}

/// A number, or null for NaN and infinities (JSON has neither).
nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json nodes_json(const std::vector<int>& order) {
  nlohmann::json out = nlohmann::json::array();
  for (int node : order) out.push_back(node + 1);
  return out;
}

nlohmann::json values_json(const std::vector<double>& values) {
  nlohmann::json out = nlohmann::json::array();
  for (double v : values) out.push_back(number_or_null(v));
  return out;
}

/// Mean delay per priority class ("1".."4", the classes present), over the nodes of that class served.
nlohmann::json mean_delay_by_priority(const std::vector<double>& delay_s, const std::vector<int>& priority) {
  double sum_s[kMaxPriority + 1] = {};
  int count[kMaxPriority + 1] = {};
  for (std::size_t i = 0; i < priority.size() && i < delay_s.size(); ++i) {
    if (std::isnan(delay_s[i]) || priority[i] < 1) continue;
    sum_s[priority[i]] += delay_s[i];
    ++count[priority[i]];
  }
  nlohmann::json by_priority = nlohmann::json::object();
  for (int p = 1; p <= kMaxPriority; ++p) {
    if (count[p] > 0) by_priority[std::to_string(p)] = sum_s[p] / count[p];
  }
  return by_priority;
}

/// The failed steps: which node, what failed, when (from the start of the round).
nlohmann::json failures_json(const std::vector<LegRecord>& legs) {
  nlohmann::json failures = nlohmann::json::array();
  for (const LegRecord& leg : legs) {
    if (leg.failure == ServiceFailure::none) continue;
    failures.push_back({{"node", leg.node + 1},
                        {"what", failure_name(leg.failure)},
                        {"arrive_s", leg.arrive_s},
                        {"gave_up_s", leg.service_end_s}});
  }
  return failures;
}

nlohmann::json round_json(const RoundRecord& r) {
  const nlohmann::json failures = failures_json(r.legs);
  return {{"round", r.round},
          {"start_s", r.start_s},
          {"planned_priority", r.planned_priority},
          {"order", nodes_json(r.order)},
          {"served", r.served()},
          {"failures", failures},
          {"revenue", r.totals.revenue},
          {"discounted_return", r.totals.discounted_return},
          {"energy_j", r.energy_j()},
          {"distance_m", r.distance_m()},
          {"duration_s", r.duration_s()},
          {"home_energy_j", r.home_energy_j},
          {"battery_swaps", r.totals.battery_swaps},
          {"collected_bytes", r.collected_bytes},
          {"lost_bytes", r.lost_bytes},
          {"nodes_alive", r.nodes_alive},
          {"nodes_given_up", r.nodes_given_up},
          {"service_delay_s", values_json(r.service_delay_s)},
          {"mean_delay_s_by_priority", mean_delay_by_priority(r.service_delay_s, r.planned_priority)},
          {"age_of_information_s", values_json(r.age_of_information_s)},
          {"mean_age_of_information_s",
           r.age_of_information_s.empty() ? nlohmann::json() : nlohmann::json(r.mean_age_of_information_s())}};
}

nlohmann::json mission_totals_json(const PolicyRecord& record, int node_count) {
  const MissionTotals t(record, node_count);
  nlohmann::json delays = nlohmann::json::array();
  for (int i = 0; i < node_count; ++i) {
    delays.push_back(t.delay_count[i] > 0 ? nlohmann::json(t.delay_sum_s[i] / t.delay_count[i]) : nlohmann::json());
  }
  nlohmann::json by_priority = nlohmann::json::object();
  for (int p = 1; p <= kMaxPriority; ++p) {
    if (t.class_count[p] > 0) by_priority[std::to_string(p)] = t.class_sum_s[p] / t.class_count[p];
  }
  return {{"rounds", record.rounds.size()},
          {"order", nlohmann::json::array()},
          {"revenue", t.revenue},
          {"discounted_return", t.discounted_return},
          {"energy_j", t.energy_j},
          {"distance_m", t.distance_m},
          {"duration_s", t.duration_s},
          {"served", t.served},
          {"failures", t.failures},
          {"battery_swaps", t.battery_swaps},
          {"collected_bytes", t.collected_bytes},
          {"lost_bytes", t.lost_bytes},
          {"nodes_alive", t.nodes_alive},
          {"mean_age_of_information_s", t.mean_age_of_information_s()},
          {"service_delay_s", delays},
          {"mean_delay_s_by_priority", by_priority}};
}

nlohmann::json node_end_json(const NodeReading& n) {
  return {{"alive", n.alive},
          {"residual_j", number_or_null(n.residual_j)},
          {"died_at_s", number_or_null(n.died_at_s)},
          {"initial_bytes", n.initial_bytes + n.initial_lost_bytes},
          {"generated_bytes", n.generated_bytes},
          {"delivered_bytes", n.delivered_bytes},
          {"lost_bytes", n.lost_bytes},
          {"buffered_bytes", n.buffered_bytes}};
}

bool is_fleet(const Scenario& scenario) { return scenario.fleet.uavs > 1; }
bool shares_medium(const Scenario& scenario) { return scenario.radio.range_m > 0.0; }

nlohmann::json position_json(const Position& p) { return nlohmann::json::array({p.x(), p.y()}); }

/// The nodes collected over the shared medium in `legs`, 1-based, in the order of the legs.
std::vector<int> collected_in_range(const std::vector<LegRecord>& legs) {
  std::vector<int> nodes;
  for (const LegRecord& leg : legs) {
    for (const RangeCollection& c : leg.range) {
      if (c.collected) nodes.push_back(c.node);
    }
  }
  return nodes;
}

/// What a leg's hover collected: the node below's upload and, with the shared medium, those in range.
double leg_uploaded_bytes(const LegRecord& leg) {
  double bytes = leg.uploaded_bytes;
  for (const RangeCollection& c : leg.range) bytes += c.collected ? c.uploaded_bytes : 0.0;
  return bytes;
}

/// A fleet's UAVs in the evaluation: each one's base, order and totals.
nlohmann::json uavs_json(const PolicyRecord& record) {
  nlohmann::json uavs = nlohmann::json::array();
  for (std::size_t k = 0; k < record.uavs.size(); ++k) {
    const UavRecord& u = record.uavs[k];
    nlohmann::json uav = {{"uav", k + 1},
                          {"base_m", position_json(u.base_m)},
                          {"order", nodes_json(u.order)},
                          {"served", u.totals.decisions - u.totals.failures + u.collected_in_range},
                          {"collected_in_range", u.collected_in_range},
                          {"revenue", u.totals.revenue},
                          {"discounted_return", u.totals.discounted_return},
                          {"energy_j", u.totals.energy_j},
                          {"distance_m", u.totals.distance_m},
                          {"duration_s", u.totals.duration_s},
                          {"battery_swaps", u.totals.battery_swaps}};
    if (!u.part.empty()) uav["part"] = nodes_json(u.part);
    if (!u.info.empty()) {
      nlohmann::json info = nlohmann::json::object();
      for (const auto& [key, value] : u.info) info[key] = value;
      uav["policy_info"] = info;  // each UAV's own instance (the run's policy_info is the first UAV's)
    }
    uavs.push_back(uav);
  }
  return uavs;
}

nlohmann::json evaluation_json(const Scenario& scenario, const PolicyRecord& record) {
  const Evaluation& e = record.evaluation;
  const nlohmann::json failures = failures_json(e.legs);
  double decisions_s = 0.0;
  for (const LegRecord& leg : e.legs) decisions_s += leg.decision_wall_s;
  int served = 0;
  for (double d : e.service_delay_s) served += std::isnan(d) ? 0 : 1;
  nlohmann::json out = {{"order", nodes_json(e.order)},
          {"served", served},
          {"failures", failures},
          {"revenue", e.totals.revenue},
          {"discounted_return", e.totals.discounted_return},
          {"energy_j", e.totals.energy_j},
          {"distance_m", e.totals.distance_m},
          {"duration_s", e.totals.duration_s},
          {"service_delay_s", values_json(e.service_delay_s)},
          {"mean_delay_s_by_priority", mean_delay_by_priority(e.service_delay_s, scenario_priorities(scenario))},
          // Wall-clock time of the policy's decisions (its first one: a planner's plan), not reproducible.
          {"decisions_wall_s", decisions_s},
          {"first_decision_wall_s", e.legs.empty() ? 0.0 : e.legs.front().decision_wall_s}};
  // What only a fleet or the shared medium has (one UAV's outputs stay as they were, byte for byte).
  if (shares_medium(scenario)) out["collected_in_range"] = nodes_json(collected_in_range(e.legs));
  if (!std::isnan(e.predicted_revenue)) {
    // The random channel: the model's expectation of the tour flown, beside what the world gave.
    out["predicted_revenue"] = e.predicted_revenue;
    out["predicted_discounted_return"] = e.predicted_discounted_return;
  }
  if (is_fleet(scenario)) {
    out["makespan_s"] = record.makespan_s;
    out["uavs"] = uavs_json(record);
  }
  return out;
}

/// The radio when it is not the paper's (fixed rates, no shared medium): the model, its parameters, the
/// rate right below the UAV.
nlohmann::json radio_json(const Scenario& scenario) {
  const Channel channel = scenario_channel(scenario);
  nlohmann::json radio = {{"model", scenario.radio.model == RadioModel::a2g ? "a2g" : "fixed"},
                          {"altitude_m", channel.altitude_m},
                          {"rate_below_bps", channel.rate_below_bps()},
                          {"latency_s", scenario.radio.latency_s},
                          {"range_m", scenario.radio.range_m}};
  if (scenario.radio.model == RadioModel::a2g) {
    const A2gParams& a = scenario.radio.a2g;
    radio["environment"] = a2g_environment_name(a.environment);
    radio["frequency_hz"] = a.frequency_hz;
    radio["bandwidth_hz"] = a.bandwidth_hz;
    radio["tx_power_dbm"] = a.tx_power_dbm;
    radio["noise_dbm_per_hz"] = a.noise_dbm_per_hz;
  }
  if (scenario.radio.in_flight.enabled()) {
    radio["in_flight_range_m"] = scenario.radio.in_flight.range_m;
    radio["rate_step_s"] = scenario.radio.in_flight.rate_step_s;
  }
  if (channel.random()) {
    // The random channel: what each upload draws, and the time-equivalent rate planners expect right below.
    const ChannelRandomness& r = channel.randomness;
    const char* fading = r.fading == Fading::rayleigh ? "rayleigh" : r.fading == Fading::rician ? "rician" : "none";
    radio["los"] = r.los == LosDraw::random ? "random" : "mean";
    radio["shadowing_db"] = r.shadowing_db;
    radio["fading"] = fading;
    radio["rician_k_db"] = r.rician_k_db;
    radio["coherence_s"] = r.coherence_s;
    radio["expected_rate_below_bps"] = expected_rate_bps(channel, 0.0);
  }
  return radio;
}

nlohmann::json fleet_json(const Scenario& scenario) {
  const Scenario::Fleet& fleet = scenario.fleet;
  nlohmann::json bases = nlohmann::json::array();
  for (int k = 0; k < fleet.uavs; ++k) bases.push_back(position_json(scenario.base_of(k)));
  nlohmann::json out = {{"uavs", fleet.uavs},
                        {"mode", fleet.mode == Scenario::Fleet::Mode::shared ? "shared" : "partition"},
                        {"bases_m", bases}};
  if (fleet.mode == Scenario::Fleet::Mode::partition) {
    out["partition"] = fleet.partition == Scenario::Fleet::Partition::kmeans ? "kmeans" : "sectors";
  }
  return out;
}

/// What --policy-in loaded: the file, its version, whether it was a transfer, and each setting that differs
/// (null where one side has no such key; differences null for a version-1 file, which records none).
nlohmann::json policy_in_json(const PolicyLoad& load) {
  auto text_or_null = [](const std::optional<std::string>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); };
  nlohmann::json differences = nlohmann::json::array();
  for (const SettingDifference& d : load.differences) {
    differences.push_back({{"key", d.key}, {"saved", text_or_null(d.saved)}, {"run", text_or_null(d.run)}});
  }
  return {{"file", load.path},
          {"version", load.version},
          {"transfer", load.transfer},
          {"differences", load.settings_recorded ? differences : nlohmann::json()}};
}

bool rounds_mode(const Scenario& scenario) { return scenario.mission.mode == Scenario::Mission::Mode::rounds; }

}  // namespace

std::string summary_json(const Scenario& scenario, const Recorder& recorder, const PolicyLoad* policy_in) {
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
    nlohmann::json run = {{"policy", record.policy},
                    {"interrupted", record.interrupted},
                    // A fleet records a row per UAV per episode: the episodes are the rows over the UAVs.
                    {"episodes", record.episodes.size() / static_cast<std::size_t>(std::max(1, scenario.fleet.uavs))},
                    {"training",
                     {{"engine", training_engine_name(record.training_engine)},
                      {"wall_s", record.training_wall_s},
                      {"decisions", record.training_decisions}}},
                    {"evaluation", record.interrupted || rounds_mode(scenario) ? nlohmann::json()
                                                                                 : evaluation_json(scenario, record)}};
    if (!rounds_mode(scenario) && (is_fleet(scenario) || shares_medium(scenario)) && !record.interrupted) {
      nlohmann::json nodes_end = nlohmann::json::array();
      for (const NodeReading& n : record.nodes_at_end) nodes_end.push_back(node_end_json(n));
      run["nodes_at_end"] = nodes_end;
    }
    if (rounds_mode(scenario)) {
      nlohmann::json rounds = nlohmann::json::array();
      for (const RoundRecord& r : record.rounds) rounds.push_back(round_json(r));
      nlohmann::json nodes_end = nlohmann::json::array();
      for (const NodeReading& n : record.nodes_at_end) nodes_end.push_back(node_end_json(n));
      run["mission_totals"] = mission_totals_json(record, static_cast<int>(scenario.nodes.size()));
      run["rounds"] = rounds;
      run["nodes_at_end"] = nodes_end;
    }
    if (!record.info.empty()) {
      nlohmann::json info = nlohmann::json::object();
      for (const auto& [key, value] : record.info) info[key] = value;
      run["policy_info"] = info;
    }
    runs.push_back(run);
  }
  nlohmann::json summary = {{"scenario", scenario.name},
                            {"mission", rounds_mode(scenario) ? "rounds" : "episodes"},
                            {"interrupted", interrupted},
                            {"seed", scenario.seed},
                            {"start_m", position_json(scenario.base_of(0))},  // where (the first) UAV flew from
                            {"nodes", nodes},
                            {"weights", {{"w1", scenario.revenue.w1}, {"w2", scenario.revenue.w2}, {"w3", scenario.revenue.w3}}},
                            {"gamma", scenario.training.learning.gamma},
                            {"hover_timeout_s", scenario.uav.hover_timeout_s},
                            {"faults", faults},
                            {"runs", runs}};
  if (policy_in != nullptr) summary["policy_in"] = policy_in_json(*policy_in);
  if (is_fleet(scenario)) summary["fleet"] = fleet_json(scenario);
  if (scenario.radio.model != RadioModel::fixed || shares_medium(scenario) || scenario.radio.in_flight.enabled()) {
    summary["radio"] = radio_json(scenario);
  }
  return summary.dump(2) + "\n";
}

std::string episodes_csv(const Recorder& recorder) { return episodes_csv(Scenario{}, recorder); }

std::string episodes_csv(const Scenario& scenario, const Recorder& recorder) {
  const bool fleet = is_fleet(scenario);
  std::string out = std::string("policy,") + (fleet ? "uav," : "") +
                    "episode,epsilon,revenue,energy_j,distance_m,duration_s,order,failures\n";
  for (const PolicyRecord& record : recorder.policies()) {
    for (const EpisodeRow& row : record.episodes) {
      out += record.policy + "," + (fleet ? std::to_string(row.uav + 1) + "," : "") + std::to_string(row.episode) + "," +
             shortest_text(row.epsilon) + "," +
             shortest_text(row.totals.revenue) + "," + shortest_text(row.totals.energy_j) + "," + shortest_text(row.totals.distance_m) + "," +
             shortest_text(row.totals.duration_s) + "," + order_text(record.order_of(row)) + "," +
             std::to_string(row.totals.failures) + "\n";
    }
  }
  return out;
}

std::string trajectory_csv(const Scenario& scenario, const Recorder& recorder) {
  // A fleet's legs say which UAV flew them; with the shared medium, which nodes the hover also collected.
  const bool fleet = is_fleet(scenario);
  const bool in_range = shares_medium(scenario);
  std::string out = std::string("policy,") + (fleet ? "uav," : "") +
                    "leg,from,to,x,y,depart_s,arrive_s,energy_j,service_end_s,distance_m,revenue,failure,round,"
                    "battery_swap,uploaded_bytes" + (in_range ? ",in_range" : "") + "\n";
  auto write = [&out, fleet, in_range](const std::string& policy, int round, const LegRecord& leg) {
    out += policy + ",";
    if (fleet) out += std::to_string(leg.uav + 1) + ",";
    out += std::to_string(leg.leg) + "," + std::to_string(leg.from_location) + "," +
           std::to_string(leg.node + 1) + "," + shortest_text(leg.to_m.x()) + "," + shortest_text(leg.to_m.y()) + "," +
           shortest_text(leg.depart_s) + "," + shortest_text(leg.arrive_s) + "," + shortest_text(leg.energy_j) + "," +
           shortest_text(leg.service_end_s) + "," + shortest_text(leg.distance_m) + "," + shortest_text(leg.revenue) + "," +
           failure_name(leg.failure) + "," + std::to_string(round) + "," + std::to_string(leg.battery_swaps) + "," +
           shortest_text(leg_uploaded_bytes(leg));
    if (in_range) {
      std::vector<int> nodes;
      for (const RangeCollection& c : leg.range) {
        if (c.collected) nodes.push_back(c.node);
      }
      out += ',';
      out += order_text(nodes);
    }
    out += "\n";
  };
  for (const PolicyRecord& record : recorder.policies()) {
    for (const LegRecord& leg : record.evaluation.legs) write(record.policy, 0, leg);  // round 0: the evaluation
    for (const RoundRecord& r : record.rounds) {
      for (const LegRecord& leg : r.legs) write(record.policy, r.round, leg);
    }
  }
  return out;
}

std::string uploads_csv(const Recorder& recorder) {
  // A row per node-to-UAV flow of the legs trajectory.csv has: the node's own upload, then those in range.
  std::string out = "policy,uav,leg,node,start_s,end_s,bytes,in_flight_bytes,los,rate_bps\n";
  auto row = [&out](const std::string& policy, const LegRecord& leg, int node, double start_s, double end_s,
                    double bytes, double in_flight_bytes, int los) {
    out += policy + "," + std::to_string(leg.uav + 1) + "," + std::to_string(leg.leg) + "," + std::to_string(node + 1) +
           "," + shortest_text(start_s) + "," + shortest_text(end_s) + "," + shortest_text(bytes) + "," +
           shortest_text(in_flight_bytes) + "," + (los < 0 ? std::string() : std::to_string(los)) + "," +
           (end_s > start_s ? shortest_text(bytes * 8.0 / (end_s - start_s)) : std::string()) + "\n";
  };
  auto write = [&row](const std::string& policy, const LegRecord& leg) {
    row(policy, leg, leg.node, leg.upload_start_s, leg.upload_end_s, leg.uploaded_bytes, leg.in_flight_bytes,
        leg.upload_los);
    // The shared medium's uploads start as the UAV arrives over the node it serves.
    for (const RangeCollection& c : leg.range) {
      row(policy, leg, c.node, leg.arrive_s, leg.arrive_s + c.end_s, c.uploaded_bytes, 0.0, -1);
    }
  };
  for (const PolicyRecord& record : recorder.policies()) {
    for (const LegRecord& leg : record.evaluation.legs) write(record.policy, leg);
    for (const RoundRecord& r : record.rounds) {
      for (const LegRecord& leg : r.legs) write(record.policy, leg);
    }
  }
  return out;
}

std::string rounds_csv(const Recorder& recorder) {
  std::string out =
      "policy,round,start_s,revenue,discounted_return,energy_j,distance_m,duration_s,served,failures,battery_swaps,"
      "collected_bytes,lost_bytes,nodes_alive,nodes_given_up,mean_age_of_information_s,order,planned_priority\n";
  for (const PolicyRecord& record : recorder.policies()) {
    for (const RoundRecord& r : record.rounds) {
      std::string priorities;
      for (int p : r.planned_priority) {
        if (!priorities.empty()) priorities += ' ';
        priorities += std::to_string(p);
      }
      out += record.policy + "," + std::to_string(r.round) + "," + shortest_text(r.start_s) + "," +
             shortest_text(r.totals.revenue) + "," + shortest_text(r.totals.discounted_return) + "," +
             shortest_text(r.energy_j()) + "," + shortest_text(r.distance_m()) + "," + shortest_text(r.duration_s()) + "," +
             std::to_string(r.served()) + "," + std::to_string(r.totals.failures) + "," +
             std::to_string(r.totals.battery_swaps) + "," + shortest_text(r.collected_bytes) + "," +
             shortest_text(r.lost_bytes) + "," + std::to_string(r.nodes_alive) + "," + std::to_string(r.nodes_given_up) +
             "," + shortest_text(r.mean_age_of_information_s()) + "," + order_text(r.order) + "," + priorities + "\n";
    }
  }
  return out;
}

namespace {

/// Width of the tables' policy column: the longest policy name, at least 12 (plugins may register long names).
int policy_column_width(const Recorder& recorder) {
  std::size_t width = 12;
  for (const PolicyRecord& record : recorder.policies()) width = std::max(width, record.policy.size());
  return static_cast<int>(width);
}

/// The stdout table of the rounds mode: the mission's totals per policy.
std::string rounds_table(const Scenario& scenario, const Recorder& recorder) {
  std::ostringstream out;
  out << scenario.name << ": " << scenario.nodes.size() << " nodes, seed " << scenario.seed << ", " << scenario.mission.rounds
      << " rounds every " << scenario.mission.round_interval_s << " s"
      << (scenario.training.engine == TrainingEngine::model ? ", learners trained in the model (no SimGrid)" : "") << "\n";
  const int name_width = policy_column_width(recorder);
  out << format_text("%-*s %8s %6s %12s %10s %7s %6s %6s %9s %6s %9s\n", name_width, "policy", "episodes", "rounds",
      "revenue", "energy_kJ", "served", "failed", "swaps", "lost_kB", "alive", "mean_aoi_s");
  for (const PolicyRecord& record : recorder.policies()) {
    const MissionTotals t(record, static_cast<int>(scenario.nodes.size()));
    out << format_text("%-*s %8zu %6zu %12.1f %10.3f %7d %6d %6d %9.1f %6d %9.1f%s\n", name_width, record.policy.c_str(),
        record.episodes.size(), record.rounds.size(), t.revenue, t.energy_j / 1000.0, t.served, t.failures,
        t.battery_swaps, t.lost_bytes / 1000.0, t.nodes_alive, t.mean_age_of_information_s(),
        record.interrupted ? "  (interrupted)" : "");
  }
  return out.str();
}

/// The stdout table of a fleet: the fleet's totals and makespan, and each UAV's order.
std::string fleet_table(const Scenario& scenario, const Recorder& recorder) {
  std::ostringstream out;
  const Scenario::Fleet& fleet = scenario.fleet;
  out << scenario.name << ": " << scenario.nodes.size() << " nodes, seed " << scenario.seed << ", " << fleet.uavs
      << " UAVs, "
      << (fleet.mode == Scenario::Fleet::Mode::shared
              ? std::string("shared pool")
              : std::string("partition by ") + (fleet.partition == Scenario::Fleet::Partition::kmeans ? "kmeans" : "sectors"))
      << "\n";
  const int name_width = policy_column_width(recorder);
  out << format_text("%-*s %8s %12s %12s %10s %10s %10s  %s\n", name_width, "policy", "episodes", "revenue",
      "disc_return", "energy_kJ", "distance_m", "makespan_s", "order by UAV");
  std::string notes;
  for (const PolicyRecord& record : recorder.policies()) {
    if (record.interrupted) {
      out << format_text("%-*s %8zu  interrupted: no evaluation\n", name_width, record.policy.c_str(),
          record.episodes.size() / static_cast<std::size_t>(fleet.uavs));
      continue;
    }
    std::string orders;
    for (std::size_t k = 0; k < record.uavs.size(); ++k) {
      orders += (k == 0 ? "" : " | ") + std::to_string(k + 1) + ": " + table_order_text(record.uavs[k].order);
    }
    for (const LegRecord& leg : record.evaluation.legs) {
      if (leg.failure == ServiceFailure::none) continue;
      notes += format_text("%s: uav %d: node %d failed (%s), gave up at %.3f s\n", record.policy.c_str(), leg.uav + 1,
          leg.node + 1, failure_name(leg.failure), leg.service_end_s);
    }
    const EpisodeTotals& t = record.evaluation.totals;
    out << format_text("%-*s %8zu %12.1f %12.1f %10.3f %10.1f %10.1f  %s\n", name_width, record.policy.c_str(),
        record.episodes.size() / static_cast<std::size_t>(fleet.uavs), t.revenue, t.discounted_return,
        t.energy_j / 1000.0, t.distance_m, record.makespan_s, orders.c_str());
  }
  out << notes;
  return out.str();
}

/// With the shared medium: how many nodes each policy's evaluation collected in range.
std::string range_notes(const Scenario& scenario, const Recorder& recorder) {
  if (!shares_medium(scenario) || rounds_mode(scenario)) return {};
  std::string notes;
  for (const PolicyRecord& record : recorder.policies()) {
    if (record.interrupted) continue;
    notes += format_text("%s: %zu nodes collected in range (radio.range_m = %s)\n", record.policy.c_str(),
        collected_in_range(record.evaluation.legs).size(), shortest_text(scenario.radio.range_m).c_str());
  }
  return notes;
}

}  // namespace

std::string comparison_table(const Scenario& scenario, const Recorder& recorder) {
  if (rounds_mode(scenario)) return rounds_table(scenario, recorder);
  if (is_fleet(scenario)) return fleet_table(scenario, recorder) + range_notes(scenario, recorder);
  std::ostringstream out;
  out << scenario.name << ": " << scenario.nodes.size() << " nodes, seed " << scenario.seed
      << (scenario.training.engine == TrainingEngine::model ? ", learners trained in the model (no SimGrid)" : "") << "\n";
  const int name_width = policy_column_width(recorder);
  out << format_text("%-*s %8s %12s %12s %10s %10s %10s  %s\n", name_width, "policy", "episodes", "revenue",
      "disc_return", "energy_kJ", "distance_m", "duration_s", "order");
  std::string notes;
  for (const PolicyRecord& record : recorder.policies()) {
    if (record.interrupted) {
      out << format_text("%-*s %8zu  interrupted: no evaluation\n", name_width, record.policy.c_str(),
          record.episodes.size());
      continue;
    }
    for (const LegRecord& leg : record.evaluation.legs) {
      if (leg.failure == ServiceFailure::none) continue;
      notes += format_text("%s: node %d failed (%s), gave up at %.3f s\n", record.policy.c_str(), leg.node + 1,
          failure_name(leg.failure), leg.service_end_s);
    }
    const EpisodeTotals& t = record.evaluation.totals;
    out << format_text("%-*s %8zu %12.1f %12.1f %10.3f %10.1f %10.1f  %s\n", name_width, record.policy.c_str(),
        record.episodes.size(), t.revenue, t.discounted_return, t.energy_j / 1000.0, t.distance_m,
        t.duration_s, table_order_text(record.evaluation.order).c_str());
  }
  out << notes << range_notes(scenario, recorder);
  return out.str();
}

std::vector<std::string> output_file_names(const Scenario& scenario) {
  std::vector<std::string> names;
  if (rounds_mode(scenario)) names.push_back("rounds.csv");
  for (const char* name : {"episodes.csv", "trajectory.csv", "uploads.csv", "summary.json"}) names.push_back(name);
  return names;
}

std::vector<OutputFile> output_files(const std::filesystem::path& dir, const Scenario& scenario, const Recorder& recorder,
                                     const PolicyLoad* policy_in) {
  std::vector<OutputFile> files;
  for (const std::string& name : output_file_names(scenario)) {
    std::string content;
    if (name == "rounds.csv") content = rounds_csv(recorder);
    if (name == "episodes.csv") content = episodes_csv(scenario, recorder);
    if (name == "trajectory.csv") content = trajectory_csv(scenario, recorder);
    if (name == "uploads.csv") content = uploads_csv(recorder);
    if (name == "summary.json") content = summary_json(scenario, recorder, policy_in);
    files.push_back({dir / name, std::move(content)});
  }
  return files;
}

void write_outputs(const std::filesystem::path& dir, const Scenario& scenario, const Recorder& recorder,
                   const PolicyLoad* policy_in) {
  write_files_atomically(output_files(dir, scenario, recorder, policy_in));
}

}  // namespace uavsim
