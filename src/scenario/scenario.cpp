#include "uavsim/scenario/scenario.hpp"

#include "uavsim/model/radio.hpp"
#include "uavsim/model/random_channel.hpp"

namespace uavsim {

DecisionProblem::Config problem_config(const Scenario& scenario, std::span<const Uplink> uplinks) {
  DecisionProblem::Config config;
  config.start_m = scenario.uav.start_m;
  config.speed_mps = scenario.uav.speed_mps;
  config.rotor = scenario.uav.rotor;
  config.weights = scenario.revenue;
  config.uav_battery = scenario.uav.battery;
  config.hover_timeout_s = scenario.uav.hover_timeout_s;
  config.channel = scenario_channel(scenario);
  config.range_m = scenario.radio.range_m;
  config.in_flight = scenario.radio.in_flight;
  config.nodes.reserve(scenario.nodes.size());
  for (std::size_t i = 0; i < scenario.nodes.size(); ++i) {
    const NodeParams params = node_params(scenario, static_cast<int>(i));
    NodeService service;
    if (i < uplinks.size()) {
      service.latency_s = uplinks[i].latency_s;
      service.rate_bps = uplinks[i].rate_bps;
    }
    service.initial_bytes = params.data.initial_bytes;
    service.generation_bps = params.data.generation_bps;
    service.buffer_bytes = params.data.buffer_bytes;
    config.nodes.push_back({scenario.nodes[i].position_m, scenario.nodes[i].priority, service});
  }
  return config;
}

DecisionProblem::Config problem_config(const Scenario& scenario) { return problem_config(scenario, radio_uplinks(scenario)); }

RunSettings run_settings(const Scenario& scenario) {
  RunSettings settings;
  settings.policies = scenario.policies;
  settings.policy_options = scenario.policy_options;
  settings.seed = scenario.seed;
  settings.schedule = scenario.training.schedule;
  settings.learning = scenario.training.learning;
  settings.mission = scenario.mission;
  settings.priority_thresholds = scenario.node_settings.priority_thresholds;
  for (int i = 0; i < static_cast<int>(scenario.nodes.size()); ++i) {
    settings.node_capacity_j.push_back(node_params(scenario, i).energy.capacity_j);
  }
  return settings;
}

Channel scenario_channel(const Scenario& scenario) {
  Channel channel;
  channel.model = scenario.radio.model;
  channel.fixed_rate_bps = scenario.radio.rate_bps;
  channel.a2g = scenario.radio.a2g;
  channel.altitude_m = scenario.altitude_m();
  channel.randomness = scenario.radio.randomness;
  channel.seed = scenario.seed;
  return channel;
}

std::vector<Uplink> radio_uplinks(const Scenario& scenario) {
  // The random channel's uploads take, on average, the time of this rate (the mean channel's otherwise).
  return std::vector<Uplink>(scenario.nodes.size(),
                             Uplink{scenario.radio.latency_s, expected_rate_bps(scenario_channel(scenario), 0.0)});
}

namespace {

// The [nodes] keys a node line may set for itself, and where each lands.
struct NodeField {
  const char* key;
  double& (*field)(NodeParams&);
};
const NodeField kNodeFields[] = {
    {"data_bytes", [](NodeParams& p) -> double& { return p.data.initial_bytes; }},
    {"generation_bps", [](NodeParams& p) -> double& { return p.data.generation_bps; }},
    {"buffer_bytes", [](NodeParams& p) -> double& { return p.data.buffer_bytes; }},
    {"battery_j", [](NodeParams& p) -> double& { return p.energy.capacity_j; }},
    {"initial_j", [](NodeParams& p) -> double& { return p.energy.initial_j; }},
    {"idle_power_w", [](NodeParams& p) -> double& { return p.energy.idle_power_w; }},
    {"tx_power_w", [](NodeParams& p) -> double& { return p.energy.tx_power_w; }},
};

}  // namespace

const std::vector<std::string>& node_override_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const NodeField& f : kNodeFields) k.emplace_back(f.key);
    return k;
  }();
  return keys;
}

NodeParams node_params(const Scenario& scenario, int index) {
  const Scenario::Nodes& defaults = scenario.node_settings;
  NodeParams p;
  p.energy = defaults.energy;
  p.data = {defaults.data_bytes, defaults.generation_bps, defaults.buffer_bytes};
  for (const auto& [key, value] : scenario.nodes.at(index).overrides) {
    for (const NodeField& f : kNodeFields) {
      if (key == f.key) f.field(p) = value;
    }
  }
  return p;
}

std::vector<int> scenario_priorities(const Scenario& scenario) {
  std::vector<int> p;
  for (const NodeSpec& n : scenario.nodes) p.push_back(n.priority);
  return p;
}

}  // namespace uavsim
