#include "uavsim/scenario/scenario.hpp"

#include "uavsim/model/radio.hpp"

namespace uavsim {

DecisionProblem::Config problem_config(const Scenario& scenario, std::span<const double> service_time_s) {
  DecisionProblem::Config config;
  config.start_m = scenario.uav.start_m;
  config.speed_mps = scenario.uav.speed_mps;
  config.rotor = scenario.uav.rotor;
  config.weights = scenario.revenue;
  config.hover_timeout_s = scenario.uav.hover_timeout_s;
  config.nodes.reserve(scenario.nodes.size());
  for (std::size_t i = 0; i < scenario.nodes.size(); ++i) {
    config.nodes.push_back({scenario.nodes[i].position_m, scenario.nodes[i].priority,
                            i < service_time_s.size() ? service_time_s[i] : 0.0});
  }
  return config;
}

std::vector<double> radio_service_times_s(const Scenario& scenario) {
  return std::vector<double>(scenario.nodes.size(), upload_time_s(scenario.node_settings.data_bytes,
                                                                  scenario.radio.rate_bps, scenario.radio.latency_s));
}

}  // namespace uavsim
