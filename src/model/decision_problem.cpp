#include "uavsim/model/decision_problem.hpp"

#include <cmath>
#include <string>

#include "uavsim/common/text.hpp"
#include "uavsim/common/errors.hpp"

namespace uavsim {

DecisionProblem::DecisionProblem(Config config) : config_(std::move(config)) {
  const int n = node_count();
  if (n < 1) throw InputError("the scenario has no nodes: at least one is needed");
  if (n > kMaxNodes) {
    throw InputError("the scenario has " + std::to_string(n) + " nodes: at most " + std::to_string(kMaxNodes));
  }
  if (!(config_.speed_mps > 0.0) || !std::isfinite(config_.speed_mps)) {
    throw InputError("the UAV speed must be finite and > 0 m/s, not " + std::to_string(config_.speed_mps));
  }
  if (!(config_.hover_timeout_s > 0.0)) {
    throw SettingError("uav.hover_timeout_s", shortest_text(config_.hover_timeout_s), "must be > 0");
  }
  for (int i = 0; i < n; ++i) {
    const NodeSite& site = config_.nodes[i];
    if (site.priority < 1 || site.priority > kMaxPriority) {
      throw InputError("node-" + std::to_string(i + 1) + " has priority " + std::to_string(site.priority) +
                       ": it must be 1..4");
    }
    if (!(site.service_time_s >= 0.0) || !std::isfinite(site.service_time_s)) {
      throw SettingError("nodes.data_bytes", "node-" + std::to_string(i + 1),
                         "its upload would take " + shortest_text(site.service_time_s) + " s: it must be finite and >= 0");
    }
    if (!(site.service_time_s < config_.hover_timeout_s)) {
      throw SettingError("uav.hover_timeout_s", shortest_text(config_.hover_timeout_s),
                         "must be longer than node-" + std::to_string(i + 1) + "'s upload (" +
                             shortest_text(site.service_time_s) + " s), or every visit to it times out");
    }
  }

  flight_power_w_ = propulsion_power_w(config_.rotor, config_.speed_mps);
  hover_power_w_ = propulsion_power_w(config_.rotor, 0.0);

  // Everything the simulation will wait for or add up must be a number: named after the setting to change.
  if (!std::isfinite(flight_power_w_) || !std::isfinite(hover_power_w_)) {
    throw SettingError("uav.speed_mps", shortest_text(config_.speed_mps),
                       "the propulsion power P(V) = " + shortest_text(flight_power_w_) + " W, P(0) = " +
                           shortest_text(hover_power_w_) + " W is not finite with the rotor parameters of [uav]");
  }
  home_legs_.resize(n + 1);
  for (int from = 0; from <= n; ++from) {
    Leg& home = home_legs_[from];
    home.distance_m = distance_m(position_of(from), config_.start_m);
    home.flight_s = home.distance_m / config_.speed_mps;
    home.energy_j = energy_j(home.flight_s, 0.0);
  }
  legs_.resize(static_cast<std::size_t>(n + 1) * n);
  for (int from = 0; from <= n; ++from) {
    for (int to = 0; to < n; ++to) {
      Leg& l = legs_[from * n + to];
      l.distance_m = distance_m(position_of(from), config_.nodes[to].position_m);
      l.flight_s = l.distance_m / config_.speed_mps;
      l.hover_s = config_.nodes[to].service_time_s;
      l.energy_j = energy_j(l.flight_s, l.hover_s);
      auto leg = [&] {
        return (from == 0 ? std::string("the start") : "node-" + std::to_string(from)) + " to node-" +
               std::to_string(to + 1);
      };
      if (!std::isfinite(l.distance_m)) {
        throw SettingError("nodes.node", "node-" + std::to_string(to + 1), "the distance from " + leg() + " is not finite");
      }
      if (!std::isfinite(l.energy_j)) {
        throw SettingError("uav.speed_mps", shortest_text(config_.speed_mps),
                           "the leg from " + leg() + " takes " + shortest_text(l.flight_s) + " s and " +
                               shortest_text(l.energy_j) + " J: they must be finite");
      }
    }
  }

  // What the battery must hold before each step, and whether a full one reaches every node and back.
  serve_and_return_j_.resize(legs_.size());
  const UavBatteryParams& battery = config_.uav_battery;
  for (int from = 0; from <= n; ++from) {
    for (int to = 0; to < n; ++to) {
      const double hover_budget_s =
          std::isinf(config_.hover_timeout_s) ? config_.nodes[to].service_time_s : config_.hover_timeout_s;
      serve_and_return_j_[from * n + to] = energy_j(leg(from, to).flight_s, hover_budget_s) + home_legs_[to + 1].energy_j;
    }
  }
  for (int to = 0; to < n; ++to) {
    const double needed_j = energy_to_serve_and_return_j(0, to);
    if (needed_j > battery.capacity_j - battery.reserve_j) {
      throw SettingError("uav.battery_j", shortest_text(battery.capacity_j),
                         "node-" + std::to_string(to + 1) + " is out of reach: the flight there, the longest hover (" +
                             shortest_text(std::isinf(config_.hover_timeout_s) ? config_.nodes[to].service_time_s
                                                                                : config_.hover_timeout_s) +
                             " s) and the flight back take " + shortest_text(needed_j) + " J, more than the battery's " +
                             shortest_text(battery.capacity_j - battery.reserve_j) + " J above its reserve");
    }
  }

  keyed_ = n <= kMaxKeyedNodes;
  if (keyed_) {
    power_of_5_.resize(n);
    std::uint64_t power = 1;
    for (int i = 0; i < n; ++i) {
      power_of_5_[i] = power;
      power *= 5;
    }
    location_stride_ = power;
  }
}

State DecisionProblem::initial_state() const {
  std::vector<int> priorities(node_count());
  for (int i = 0; i < node_count(); ++i) priorities[i] = config_.nodes[i].priority;
  return initial_state(priorities);
}

State DecisionProblem::initial_state(std::span<const int> priorities, int location) const {
  if (static_cast<int>(priorities.size()) != node_count()) {
    throw InputError("a state needs " + std::to_string(node_count()) + " priorities, not " +
                     std::to_string(priorities.size()));
  }
  if (location < 0 || location > node_count()) {
    throw InputError("location " + std::to_string(location) + " is outside 0.." + std::to_string(node_count()));
  }
  State state;
  state.location = location;
  for (int i = 0; i < node_count(); ++i) {
    const int sp = priorities[i];
    if (sp < 0 || sp > kMaxPriority) {
      throw InputError("node-" + std::to_string(i + 1) + " has priority " + std::to_string(sp) + ": it must be 0..4");
    }
    state.priority[i] = static_cast<std::uint8_t>(sp);
    state.priority_sum += sp;
    if (sp > 0) state.waiting_mask |= std::uint64_t{1} << i;
    if (keyed_) state.key += sp * power_of_5_[i];
  }
  if (keyed_) state.key += static_cast<std::uint64_t>(location) * location_stride_;
  return state;
}

}  // namespace uavsim
