#pragma once
// The decision problem of the paper, defined once and free of SimGrid: what the UAV knows when it picks
// the next node (the state), what it may pick (the actions), and what one step costs and earns. The
// learners, the exact optimum, the offline trainer and the SimGrid actors all use this one definition.
//
// State S = {L_uav, L_nd, Omega_nd} (paper, Sec. III): the node locations L_nd are fixed for a scenario, so
// a state is the UAV's location (its start or one of the nodes) and the priority-or-zero vector Omega
// (sp 1..4 while a node waits, 0 once served). Actions: the nodes still waiting. A step flies straight to
// the chosen node at speed V, hovers there while it uploads, and earns the revenue of eq. 5 over the
// elapsed time t_s (flight plus hover) and the energy spent in it (P(V) in flight, P(0) in hover).
//
// A failed step (uavsim's extension, docs/reliability.md): when the node's upload fails or times out, the
// UAV gives up after at most `hover_timeout_s` of hovering and goes on. The step is defined here once, for
// the simulation, the model world and the learners alike: the UAV is over the node, the node leaves the
// waiting set with sp 0 (it is not visited again in the episode) exactly as if served, and the revenue is
// eq. 5 with served priority 0: no w1 reward, while the delay penalty of the other waiting nodes and the
// energy penalty of the flight and the hover apply in full.

#include <array>
#include <cmath>
#include <bit>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "uavsim/model/geometry.hpp"
#include "uavsim/model/propulsion.hpp"
#include "uavsim/model/revenue.hpp"
#include "uavsim/model/uav_battery.hpp"

namespace uavsim {

inline constexpr int kMaxNodes = 64;        ///< nodes a problem may hold (one bit each in a mask)
inline constexpr int kMaxKeyedNodes = 26;   ///< nodes for which states have an integer key (tabular learners)
inline constexpr int kMaxPriority = 4;      ///< service priorities are 1 (low) .. 4 (very high)

/// A sensor node as the decision problem sees it.
struct NodeSite {
  Position position_m;          ///< where the node stands
  int priority = 1;             ///< its service priority at the start, 1..4
  double service_time_s = 0.0;  ///< hover time for its upload: data * 8 / rate + latency (0: negligible)
};

/// One state of the decision problem. Cheap to copy; no allocation.
struct State {
  int location = 0;                ///< 0: the UAV's start (its base); i + 1: node i
  std::uint64_t waiting_mask = 0;  ///< bit i set while node i waits to be served
  int priority_sum = 0;            ///< sum of `priority` (served nodes count 0)
  std::uint64_t key = 0;           ///< (location, Omega) as one integer, in [0, state_count()); see keyed()
  std::array<std::uint8_t, kMaxNodes> priority{};  ///< Omega: sp 1..4 while waiting, 0 once served
};

/// One leg: from a location to a node, then the hover over it for its upload.
struct Leg {
  double distance_m = 0.0;  ///< straight-line flight distance
  double flight_s = 0.0;    ///< distance / speed
  double hover_s = 0.0;     ///< the node's service time
  double energy_j = 0.0;    ///< P(V) * flight_s + P(0) * hover_s
  double duration_s() const { return flight_s + hover_s; }  ///< t_s: flight plus hover
};

/// How the service of a step ended: the node's upload completed, or it failed or timed out and the UAV
/// gave up (a failed step: no reward for the node, which leaves the waiting set all the same).
enum class ServiceEnd : std::uint8_t { served, failed };

/// What the model predicts for one step: the leg and its revenue.
struct StepOutcome {
  Leg leg;  ///< its duration and energy
  double revenue = 0.0;  ///< eq. 5 over the leg
};

/// Calls `f(node)` for every node whose bit is set in `mask`, lowest index first.
template <class F>
inline void for_each_node(std::uint64_t mask, F&& f) {
  while (mask != 0) {
    f(std::countr_zero(mask));
    mask &= mask - 1;
  }
}

/// The decision problem of a scenario: nodes, speed, P(V) and the weights of eq. 5, with every leg
/// precomputed. Immutable once built; shared by every engine and policy of a run.
class DecisionProblem {
 public:
  /// What defines a problem; checked by the constructor.
  struct Config {
    Position start_m{0.0, 0.0};   ///< the UAV's start (and base)
    std::vector<NodeSite> nodes;  ///< node-1 .. node-n
    double speed_mps = 5.0;       ///< cruise speed V
    RotaryWingParams rotor;       ///< P(V)
    RevenueWeights weights;       ///< eq. 5
    /// The longest the UAV hovers over a node for its upload before it gives up (a failed step); every
    /// node's service time must fit in it. Infinity: it never gives up.
    double hover_timeout_s = std::numeric_limits<double>::infinity();
    /// The UAV's battery: every node must be reachable from the base and back on a full one.
    UavBatteryParams uav_battery;
  };

  /// Checks the configuration (at least one node, at most kMaxNodes, priorities 1..4, speed > 0, hover
  /// timeout > 0 and no shorter than any service time) and precomputes every leg. Throws InputError naming
  /// the bad value (SettingError "uav.hover_timeout_s" for a timeout too short).
  explicit DecisionProblem(Config config);

  int node_count() const { return static_cast<int>(config_.nodes.size()); }  ///< n
  const NodeSite& node(int index) const { return config_.nodes[index]; }  ///< node `index`, 0-based
  const Config& config() const { return config_; }  ///< as given to the constructor
  const RevenueWeights& weights() const { return config_.weights; }  ///< w1, w2, w3 of eq. 5
  double speed_mps() const { return config_.speed_mps; }  ///< V
  double flight_power_w() const { return flight_power_w_; }  ///< P(V) at the cruise speed
  double hover_power_w() const { return hover_power_w_; }    ///< P(0)
  double hover_timeout_s() const { return config_.hover_timeout_s; }  ///< the longest hover for an upload
  /// The UAV's energy over `flight_s` at speed V and `hover_s` in hover: P(V) flight_s + P(0) hover_s.
  double energy_j(double flight_s, double hover_s) const { return flight_power_w_ * flight_s + hover_power_w_ * hover_s; }

  /// Where location `location` (0: start, i + 1: node i) is.
  const Position& position_of(int location) const {
    return location == 0 ? config_.start_m : config_.nodes[location - 1].position_m;
  }

  /// The UAV at its start, every node waiting with its scenario priority.
  State initial_state() const;
  /// The UAV at `location`, node i waiting with `priorities[i]` (1..4) or already served (0).
  State initial_state(std::span<const int> priorities, int location = 0) const;

  /// Whether no node waits: the end of an episode.
  static bool is_terminal(const State& state) { return state.waiting_mask == 0; }
  /// Whether `node` still waits in `state`.
  static bool is_waiting(const State& state, int node) { return (state.waiting_mask >> node) & 1u; }

  /// The state after serving `node` (which must be waiting), or failing to: the UAV over it, its sp set to 0.
  State next_state(const State& state, int node) const {
    State next = state;
    const int sp = next.priority[node];
    next.priority[node] = 0;
    next.priority_sum -= sp;
    next.waiting_mask &= ~(std::uint64_t{1} << node);
    if (keyed_) {
      next.key += static_cast<std::uint64_t>(node + 1 - state.location) * location_stride_;
      next.key -= sp * power_of_5_[node];
    }
    next.location = node + 1;
    return next;
  }

  /// The analytic leg from `from_location` to `node`.
  const Leg& leg(int from_location, int node) const { return legs_[from_location * node_count() + node]; }

  /// The flight from `location` back to the base (the start): no hover. Rounds end with it, and the UAV
  /// takes it when its battery would not see it through the next step.
  const Leg& home_leg(int location) const { return home_legs_[location]; }

  /// What the UAV's battery must still hold before it flies from `from_location` to `node`: the flight
  /// there, the longest hover it may need (the hover timeout, or the node's service time when the UAV never
  /// gives up) and the flight home from the node. The UAV never takes a step that could strand it.
  double energy_to_serve_and_return_j(int from_location, int node) const {
    return serve_and_return_j_[from_location * node_count() + node];
  }
  /// The UAV's battery.
  const UavBatteryParams& uav_battery() const { return config_.uav_battery; }

  /// Eq. 5 for the step to `node` from `state`, given the elapsed time and energy of the step (measured by
  /// the simulation, or predicted by leg()). A failed step earns it with served priority 0.
  double revenue(const State& state, int node, double elapsed_s, double energy_j,
                 ServiceEnd end = ServiceEnd::served) const {
    const int sp = state.priority[node];
    return uavsim::revenue(config_.weights, end == ServiceEnd::served ? sp : 0, state.priority_sum - sp, elapsed_s,
                           energy_j);
  }

  /// The model's prediction for serving `node` from `state`.
  StepOutcome step(const State& state, int node) const {
    const Leg& l = leg(state.location, node);
    return {l, revenue(state, node, l.duration_s(), l.energy_j)};
  }

  /// Whether states carry an integer key (n <= kMaxKeyedNodes): what tabular learners index by.
  bool keyed() const { return keyed_; }
  /// Number of distinct keys: (n + 1) locations times 5^n priority vectors.
  std::uint64_t state_count() const { return location_stride_ * static_cast<std::uint64_t>(node_count() + 1); }

 private:
  Config config_;
  double flight_power_w_;
  double hover_power_w_;
  std::vector<Leg> legs_;                 // (n + 1) x n, row = from location
  std::vector<Leg> home_legs_;            // n + 1: from each location to the base
  std::vector<double> serve_and_return_j_;  // (n + 1) x n, as legs_
  bool keyed_;
  std::uint64_t location_stride_ = 0;     // 5^n
  std::vector<std::uint64_t> power_of_5_; // 5^i
};

}  // namespace uavsim
