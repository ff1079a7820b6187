#include "uavsim/model/decision_problem.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "uavsim/common/text.hpp"
#include "uavsim/common/errors.hpp"
#include "uavsim/model/shared_medium.hpp"

namespace uavsim {

DecisionProblem::DecisionProblem(Config config) : config_(std::move(config)) {
  const int n = node_count();
  if (n < 1) throw InputError("the scenario has no nodes: at least one is needed");
  // The distance table is the one thing that grows as n^2: refuse what would not fit, rather than fail to
  // allocate it (4 GiB: about 23,000 nodes).
  constexpr double kMaxDistanceTableBytes = 4.0 * (1ull << 30);
  const double table_bytes = (n + 1.0) * n * sizeof(double);
  if (table_bytes > kMaxDistanceTableBytes) {
    throw InputError("the scenario has " + std::to_string(n) + " nodes: its (n + 1) x n distance table would take " +
                     shortest_text(table_bytes / (1ull << 30)) + " GiB, more than 4 GiB");
  }
  if (!(config_.speed_mps > 0.0) || !std::isfinite(config_.speed_mps)) {
    throw InputError("the UAV speed must be finite and > 0 m/s, not " + std::to_string(config_.speed_mps));
  }
  if (!(config_.hover_timeout_s > 0.0)) {
    throw SettingError("uav.hover_timeout_s", shortest_text(config_.hover_timeout_s), "must be > 0");
  }
  fixed_hover_s_.resize(n);
  fixed_upload_bytes_.resize(n);
  fixed_transfer_s_.resize(n);
  for (int i = 0; i < n; ++i) {
    const NodeSite& site = config_.nodes[i];
    const NodeService& service = site.service;
    if (site.priority < 1 || site.priority > kMaxPriority) {
      throw InputError("node-" + std::to_string(i + 1) + " has priority " + std::to_string(site.priority) +
                       ": it must be 1..4");
    }
    fixed_upload_bytes_[i] = NodeService::upload_bytes(service.bytes_at(service.initial_bytes, 0.0));
    fixed_hover_s_[i] = service.upload_time_s(fixed_upload_bytes_[i]);
    fixed_transfer_s_[i] = service.transfer_s(fixed_upload_bytes_[i]);
    const double longest_s = service.longest_upload_s();
    if (!(fixed_hover_s_[i] >= 0.0) || !(longest_s >= 0.0) || !std::isfinite(longest_s)) {
      throw SettingError("nodes.data_bytes", "node-" + std::to_string(i + 1),
                         "its upload would take " + shortest_text(longest_s) + " s: it must be finite and >= 0");
    }
    if (!(longest_s < config_.hover_timeout_s)) {
      throw SettingError("uav.hover_timeout_s", shortest_text(config_.hover_timeout_s),
                         "must be longer than node-" + std::to_string(i + 1) + "'s " +
                             (service.generation_bps > 0.0 ? "upload of a full buffer (" : "upload (") +
                             shortest_text(longest_s) + " s), or every visit to it times out");
    }
    time_dependent_ = time_dependent_ || service.generation_bps > 0.0;
  }

  flight_power_w_ = propulsion_power_w(config_.rotor, config_.speed_mps);
  hover_power_w_ = propulsion_power_w(config_.rotor, 0.0);

  // Everything the simulation will wait for or add up must be a number: named after the setting to change.
  if (!std::isfinite(flight_power_w_) || !std::isfinite(hover_power_w_)) {
    throw SettingError("uav.speed_mps", shortest_text(config_.speed_mps),
                       "the propulsion power P(V) = " + shortest_text(flight_power_w_) + " W, P(0) = " +
                           shortest_text(hover_power_w_) + " W is not finite with the rotor parameters of [uav]");
  }
  build_start_distances();
  // Between the nodes: the same for every start, so built once and shared by a fleet's problems.
  auto tables = std::make_shared<NodeTables>();
  tables->distances_m.resize(static_cast<std::size_t>(n) * n);
  for (int from = 1; from <= n; ++from) {
    for (int to = 0; to < n; ++to) {
      const double d_m = ::uavsim::distance_m(position_of(from), config_.nodes[to].position_m);
      tables->distances_m[static_cast<std::size_t>(from - 1) * n + to] = d_m;
      check_leg(from, to, d_m);
    }
  }
  tables_ = tables;
  node_distances_m_ = tables->distances_m.data();

  build_home_legs();

  // The shared medium: every node's neighbours within range, nearest first, at the channel's rate from above it.
  if (!(config_.range_m >= 0.0) || !std::isfinite(config_.range_m)) {
    throw SettingError("radio.range_m", shortest_text(config_.range_m), "must be finite and >= 0");
  }
  if (shares_medium()) {
    const double receiver_bps = receiver_rate_bps();
    if (!(receiver_bps > 0.0) || !std::isfinite(receiver_bps)) {
      throw SettingError("radio.range_m", shortest_text(config_.range_m),
                         "the receiver's rate (the channel's right below the UAV) is " + shortest_text(receiver_bps) +
                             " bit/s: it must be finite and > 0");
    }
    tables->in_range.resize(n);
    for (int a = 0; a < n; ++a) {
      std::vector<RangeNeighbour>& around = tables->in_range[a];
      for (int j = 0; j < n; ++j) {
        const double d_m = ::uavsim::distance_m(config_.nodes[a].position_m, config_.nodes[j].position_m);
        if (j == a || d_m > config_.range_m) continue;
        around.push_back({j, d_m, config_.channel.rate_bps(d_m)});
      }
      std::sort(around.begin(), around.end(), [](const RangeNeighbour& x, const RangeNeighbour& y) {
        return x.distance_m < y.distance_m || (x.distance_m == y.distance_m && x.node < y.node);
      });
    }
  }
  build_keys();
  build_leg_tables();
}

DecisionProblem::DecisionProblem(const DecisionProblem& same_nodes, Position start_m)
    : config_(same_nodes.config_),
      flight_power_w_(same_nodes.flight_power_w_),
      hover_power_w_(same_nodes.hover_power_w_),
      tables_(same_nodes.tables_),
      node_distances_m_(same_nodes.node_distances_m_),
      fixed_hover_s_(same_nodes.fixed_hover_s_),
      fixed_upload_bytes_(same_nodes.fixed_upload_bytes_),
      fixed_transfer_s_(same_nodes.fixed_transfer_s_),
      time_dependent_(same_nodes.time_dependent_) {
  config_.start_m = start_m;
  // The nodes, the speed and the powers are same_nodes's, checked there; what depends on the start is not.
  build_start_distances();
  build_home_legs();
  build_keys();
  build_leg_tables();
}

void DecisionProblem::check_leg(int from, int to, double d_m) const {
  auto leg = [&] {
    return (from == 0 ? std::string("the start") : "node-" + std::to_string(from)) + " to node-" + std::to_string(to + 1);
  };
  if (!std::isfinite(d_m)) {
    throw SettingError("nodes.node", "node-" + std::to_string(to + 1), "the distance from " + leg() + " is not finite");
  }
  const double flight_s = d_m / config_.speed_mps;
  const double energy = energy_j(flight_s, fixed_hover_s_[to]);
  if (!std::isfinite(energy)) {
    throw SettingError("uav.speed_mps", shortest_text(config_.speed_mps),
                       "the leg from " + leg() + " takes " + shortest_text(flight_s) + " s and " +
                           shortest_text(energy) + " J: they must be finite");
  }
}

void DecisionProblem::build_start_distances() {
  const int n = node_count();
  start_distances_m_.resize(static_cast<std::size_t>(n));
  for (int to = 0; to < n; ++to) {
    const double d_m = ::uavsim::distance_m(config_.start_m, config_.nodes[to].position_m);
    start_distances_m_[to] = d_m;
    check_leg(0, to, d_m);
  }
}

void DecisionProblem::build_home_legs() {
  const int n = node_count();
  // The flight home from every location, once: the UAV weighs it before every step (a square root and a
  // division that the per-decision path would otherwise repeat).
  home_legs_.resize(static_cast<std::size_t>(n) + 1);
  for (int location = 0; location <= n; ++location) {
    Leg& home = home_legs_[location];
    home.distance_m = ::uavsim::distance_m(position_of(location), config_.start_m);
    home.flight_s = home.distance_m / config_.speed_mps;
    home.energy_j = energy_j(home.flight_s, 0.0);
  }

  // Whether a full battery reaches every node and back, with the longest hover it may need there.
  const UavBatteryParams& battery = config_.uav_battery;
  for (int to = 0; to < n; ++to) {
    const double hover_budget_s =
        std::isinf(config_.hover_timeout_s) ? config_.nodes[to].service.longest_upload_s() : config_.hover_timeout_s;
    const double needed_j = energy_j(distance_m(0, to) / config_.speed_mps, hover_budget_s) + home_leg(to + 1).energy_j;
    if (needed_j > battery.capacity_j - battery.reserve_j) {
      throw SettingError("uav.battery_j", shortest_text(battery.capacity_j),
                         "node-" + std::to_string(to + 1) + " is out of reach: the flight there, the longest hover (" +
                             shortest_text(hover_budget_s) + " s) and the flight back take " + shortest_text(needed_j) +
                             " J, more than the battery's " + shortest_text(battery.capacity_j - battery.reserve_j) +
                             " J above its reserve");
    }
  }
}

void DecisionProblem::build_keys() {
  const int n = node_count();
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

void DecisionProblem::build_leg_tables() {
  const int n = node_count();
  hover_budget_is_service_ = std::isinf(config_.hover_timeout_s);
  if (n > kLegTableNodes) return;
  auto tables = std::make_shared<LegTables>();
  tables->flight_s.resize(static_cast<std::size_t>(n + 1) * n);
  for (int from = 0; from <= n; ++from) {
    for (int to = 0; to < n; ++to) tables->flight_s[leg_index(from, to)] = flight_s(from, to);  // computed: no table yet
  }
  leg_flight_s_ = tables->flight_s.data();
  // The energy to serve and return depends on the leg alone unless the hover budget is a service time that
  // depends on more: collection in flight (the upload starts on the way), or sensing nodes (on the arrival
  // time). A state whose nodes hold other data than the scenario's (State::start_bytes) is computed too.
  if (!collects_in_flight() && (!hover_budget_is_service_ || !time_dependent_)) {
    State at;  // the scenario's data (start_bytes null)
    tables->serve_and_return_j.resize(tables->flight_s.size());
    for (int from = 0; from <= n; ++from) {
      at.location = from;
      for (int to = 0; to < n; ++to) tables->serve_and_return_j[leg_index(from, to)] = serve_and_return_j(at, to);
    }
    serve_and_return_j_ = tables->serve_and_return_j.data();
  }
  leg_tables_ = std::move(tables);
}

void DecisionProblem::assign_state(std::span<const std::uint8_t> priorities, int location, double time_s,
                                   State& out) const {
  out.location = location;
  out.priority.assign(priorities.begin(), priorities.end());
  out.priority_sum = 0;
  out.waiting_count = 0;
  out.time_s = time_s;
  out.key = 0;
  out.start_bytes.reset();
  for (int i = 0; i < node_count(); ++i) {
    const int sp = out.priority[i];
    out.priority_sum += sp;
    if (sp > 0) ++out.waiting_count;
    if (keyed_) out.key += sp * power_of_5_[i];
  }
  if (keyed_) out.key += static_cast<std::uint64_t>(location) * location_stride_;
  out.waiting_mask = waiting_mask_of(out.priority);
}

DecisionProblem::SharedHover DecisionProblem::shared_hover(const State& state, int node, double arrive_s,
                                                           std::span<const int> candidates,
                                                           std::vector<RangeCollection>& collected) const {
  // Flow 0 is the node below; then the candidates taken so far. Scratch kept from call to call.
  thread_local std::vector<double> bytes, rates_bps, ends_s;
  thread_local std::vector<int> taken;
  const NodeService& below = config_.nodes[node].service;
  bytes.assign(1, upload_bytes_at(state, node, arrive_s));
  rates_bps.assign(1, below.rate_bps);
  taken.clear();
  const double receiver_bps = receiver_rate_bps();
  const std::span<const RangeNeighbour> around = in_range(node);
  for (int candidate : candidates) {
    double rate_bps = 0.0;
    for (const RangeNeighbour& n : around) {
      if (n.node == candidate) rate_bps = n.rate_bps;
    }
    if (!(rate_bps > 0.0)) continue;  // not in range of this node
    bytes.push_back(upload_bytes_at(state, candidate, arrive_s));
    rates_bps.push_back(rate_bps);
    ends_s.resize(bytes.size());
    shared_upload_ends(bytes, rates_bps, receiver_bps, below.latency_s, ends_s);
    if (*std::max_element(ends_s.begin(), ends_s.end()) < config_.hover_timeout_s) {
      taken.push_back(candidate);
    } else {
      bytes.pop_back();
      rates_bps.pop_back();
    }
  }
  ends_s.resize(bytes.size());
  shared_upload_ends(bytes, rates_bps, receiver_bps, below.latency_s, ends_s);
  SharedHover hover;
  hover.target_s = ends_s[0];
  hover.hover_s = *std::max_element(ends_s.begin(), ends_s.end());
  collected.clear();
  for (std::size_t k = 0; k < taken.size(); ++k) {
    RangeCollection& c = collected.emplace_back();
    c.node = taken[k];
    c.uploaded_bytes = bytes[k + 1];
    c.end_s = ends_s[k + 1];
    hover.collected_priority += state.priority[taken[k]];
  }
  return hover;
}

DecisionProblem::SharedHover DecisionProblem::predicted_shared_hover(const State& state, int node, double flight_s,
                                                                     std::vector<RangeCollection>* collected) const {
  thread_local std::vector<int> candidates;
  thread_local std::vector<RangeCollection> scratch;
  range_candidates(state, node, candidates);
  return shared_hover(state, node, state.time_s + flight_s, candidates, collected != nullptr ? *collected : scratch);
}

State DecisionProblem::initial_state() const {
  std::vector<int> priorities(node_count());
  for (int i = 0; i < node_count(); ++i) priorities[i] = config_.nodes[i].priority;
  return initial_state(priorities);
}

State DecisionProblem::initial_state(std::span<const int> priorities, int location, StartData start_bytes) const {
  if (static_cast<int>(priorities.size()) != node_count()) {
    throw InputError("a state needs " + std::to_string(node_count()) + " priorities, not " +
                     std::to_string(priorities.size()));
  }
  if (location < 0 || location > node_count()) {
    throw InputError("location " + std::to_string(location) + " is outside 0.." + std::to_string(node_count()));
  }
  if (start_bytes && static_cast<int>(start_bytes->size()) != node_count()) {
    throw InputError("a state's start data needs " + std::to_string(node_count()) + " values, not " +
                     std::to_string(start_bytes->size()));
  }
  State state;
  state.location = location;
  state.priority.resize(node_count());
  state.start_bytes = std::move(start_bytes);
  for (int i = 0; i < node_count(); ++i) {
    const int sp = priorities[i];
    if (sp < 0 || sp > kMaxPriority) {
      throw InputError("node-" + std::to_string(i + 1) + " has priority " + std::to_string(sp) + ": it must be 0..4");
    }
    state.priority[i] = static_cast<std::uint8_t>(sp);
    state.priority_sum += sp;
    if (sp > 0) ++state.waiting_count;
    if (keyed_) state.key += sp * power_of_5_[i];
  }
  if (keyed_) state.key += static_cast<std::uint64_t>(location) * location_stride_;
  state.waiting_mask = waiting_mask_of(state.priority);
  return state;
}

}  // namespace uavsim
