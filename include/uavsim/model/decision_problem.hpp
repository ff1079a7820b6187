#pragma once
// The decision problem of the paper, defined once and free of SimGrid: what the UAV knows when it picks
// the next node (the state), what it may pick (the actions), and what one step costs and earns. The
// learners, the exact optimum, the planners, the offline trainer and the SimGrid actors all use this one
// definition.
//
// State S = {L_uav, L_nd, Omega_nd} (paper, Sec. III): the node locations L_nd are fixed for a scenario, so
// a state is the UAV's location (its start or one of the nodes) and the priority-or-zero vector Omega
// (sp 1..4 while a node waits, 0 once served). Actions: the nodes still waiting. A step flies straight to
// the chosen node at speed V, hovers there while it uploads, and earns the revenue of eq. 5 over the
// elapsed time t_s (flight plus hover) and the energy spent in it (P(V) in flight, P(0) in hover).
//
// The service time (uavsim's, the paper takes it as negligible) is one model for every world and policy:
// a node uploads what it holds when the UAV arrives over it, over its uplink (the route's narrowest link):
//
//   bytes_i(t) = min(B_i, b_i + g_i / 8 * t),   hover_i(t) = latency_i + 8 floor(bytes_i(t)) / rate_i
//
// with b_i what it held at the start of the episode (or round), g_i its sensing rate in bit/s, B_i its
// buffer, and t the arrival time from the episode's start. An upload carries the whole bytes the node
// holds (SimGrid transfers whole bytes); the fraction of a byte sensed so far stays in its buffer. A state therefore also carries its time from
// the episode's start, and may carry what each node held at that start (the rounds mode's forecast from
// the nodes' last collections); without one, every node starts with its scenario data. With no sensing
// (g = 0, the paper's experiments) the service time does not depend on time, and leg() is exact.
// Planners whose own state has no time in it (the DP's (location, set), a planned tour's legs) use
// leg_at_plan_start(): each node's service time as it would be at the plan's start, which is exact
// without sensing and says so in their outputs with it (fixed_service()).
//
// A failed step (uavsim's extension, docs/reliability.md): when the node's upload fails or times out, the
// UAV gives up after at most `hover_timeout_s` of hovering and goes on. The step is defined here once, for
// the simulation, the model world and the learners alike: the UAV is over the node, the node leaves the
// waiting set with sp 0 (it is not visited again in the episode) exactly as if served, and the revenue is
// eq. 5 with served priority 0: no w1 reward, while the delay penalty of the other waiting nodes and the
// energy penalty of the flight and the hover apply in full.
//
// The channel (model/channel.hpp) sets each node's uplink rate: `fixed` (the paper's reproduction) or the
// air-to-ground model at the UAV's altitude, whose rate right above a node is the node's NodeService rate.
// The shared medium (uavsim's extension, [radio] range_m > 0): hovering over node a, the UAV also collects
// from other nodes waiting within range_m metres of a (horizontally), nearest first, each at the channel's
// rate from above a, as long as every upload still ends within the hover timeout; the uploads share the
// UAV's receiver (capacity: the rate right below it) as model/shared_medium.hpp says, and the hover lasts
// until the last of them ends. The step then serves the set S (a, if its upload completed, and the nodes
// collected): eq. 5 generalised, with the other waiting nodes' sp the delay term charges,
//
//   R = w1 sum_{j in S} sp_j - w2 (sum_{i waiting, i not in S} sp_i) t_s - w3 E
//
// and every node of S leaves the waiting set. With range_m = 0 (the default) S is {a}: eq. 5 as above.
//
// Size: a problem holds any number of nodes; it keeps the (n + 1) x n distances (8 bytes each: 8 MB at
// 1000 nodes): n from its start, and the n x n between the nodes, which depend on the layout alone and
// which the problems of a fleet's UAVs (the same nodes, each UAV's base its start) share, as they share the
// shared medium's neighbour lists (DecisionProblem(const DecisionProblem&, Position)): K UAVs on n nodes
// hold one n x n table, not K. Only the tabular learners (a state key below 2^64: kMaxKeyedNodes) and the
// exact optimum ((n + 1) 2^n values) have limits of their own.

#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "uavsim/model/channel.hpp"
#include "uavsim/model/geometry.hpp"
#include "uavsim/model/in_flight.hpp"
#include "uavsim/model/propulsion.hpp"
#include "uavsim/model/radio.hpp"
#include "uavsim/model/revenue.hpp"
#include "uavsim/model/uav_battery.hpp"

namespace uavsim {

/// Nodes for which states have an integer key: (n + 1) 5^n < 2^64 up to 25 nodes (at 26, 27 x 5^26 is
/// about 4.0e19 > 1.8e19). The tabular learners refuse larger problems.
inline constexpr int kMaxKeyedNodes = 25;
inline constexpr int kMaxPriority = 4;  ///< service priorities are 1 (low) .. 4 (very high)
/// Up to this many nodes, a state also keeps its waiting set as a bit mask (State::waiting_mask), which the
/// learners' loops over the waiting nodes walk: testing each node of the priority vector is a branch that
/// the processor cannot predict (which nodes wait changes at every step), a mask's loop mispredicts only at
/// its end.
inline constexpr int kMaskedNodes = 64;
/// Up to this many nodes, a problem tables each leg's flight time and the energy the UAV must hold before it
/// (DecisionProblem::flight_s, energy_to_serve_and_return_j): (n + 1) x n doubles each, 33 KB at 64 nodes.
/// Every decision reads both, and they cost two divisions otherwise; above, they are computed at each call.
inline constexpr int kLegTableNodes = 64;

/// How long a node's upload takes: what it holds when the UAV arrives, over its uplink.
struct NodeService {
  double latency_s = 0.0;  ///< of each upload
  double rate_bps = std::numeric_limits<double>::infinity();  ///< the uplink's rate (its narrowest link), bit/s
  double initial_bytes = 0.0;   ///< held at the start of an episode
  double generation_bps = 0.0;  ///< sensing data added to the buffer, bit/s
  double buffer_bytes = std::numeric_limits<double>::infinity();  ///< what the buffer holds at most

  /// A service time that is always `service_s` (no data: the latency alone).
  static NodeService fixed(double service_s) {
    NodeService s;
    s.latency_s = service_s;
    return s;
  }
  /// What the node holds `t_s` after holding `start_bytes`, with no upload in between.
  double bytes_at(double start_bytes, double t_s) const {
    return std::min(buffer_bytes, start_bytes + generation_bps / 8.0 * t_s);
  }
  /// What an upload of a node holding `held_bytes` carries: its whole bytes.
  static double upload_bytes(double held_bytes) { return std::floor(held_bytes); }
  /// The upload of `bytes`: latency + 8 bytes / rate (radio.hpp: what SimGrid's CM02 model gives a lone
  /// transfer).
  double upload_time_s(double bytes) const { return ::uavsim::upload_time_s(bytes, rate_bps, latency_s); }
  /// The transfer of `bytes` after the latency as SimGrid's clock carries it: at the link's bandwidth in
  /// bytes per second, bytes / (rate / 8) (0 without data). upload_time_s but for the last bits.
  double transfer_s(double bytes) const { return bytes > 0.0 ? bytes / (rate_bps / 8.0) : 0.0; }
  /// The longest an upload can take: of a full buffer when the node senses, else of its initial data.
  double longest_upload_s() const {
    return upload_time_s(upload_bytes(generation_bps > 0.0 ? buffer_bytes : std::min(initial_bytes, buffer_bytes)));
  }
};

/// A sensor node as the decision problem sees it.
struct NodeSite {
  Position position_m;  ///< where the node stands
  int priority = 1;     ///< its service priority at the start, 1..4
  NodeService service;  ///< its upload (none by default: the paper's negligible service time)
};

/// A node collected over the shared medium while the UAV hovered over another one (radio.range_m).
struct RangeCollection {
  int node = 0;                 ///< 0-based
  double uploaded_bytes = 0.0;  ///< what its upload carried
  double end_s = 0.0;           ///< from the UAV's arrival: the end of its upload (or when it failed)
  double reported_residual_j = std::numeric_limits<double>::quiet_NaN();  ///< its report (NaN: none)
  bool collected = true;        ///< false: its upload failed; the node still waits
};

/// A node within range of another: which, and its uplink's rate when the UAV hovers over the other.
struct RangeNeighbour {
  int node = 0;          ///< 0-based
  double distance_m = 0.0;  ///< horizontal
  double rate_bps = 0.0;    ///< the channel's rate at that distance
};

/// What each node held at the start of an episode or round, when it is not the scenario's data (the
/// rounds mode forecasts it from the nodes' last collections). Shared by the states of one episode.
using StartData = std::shared_ptr<const std::vector<double>>;

/// One state of the decision problem. Copying allocates (the priority vector): the episode loop reuses
/// two states, and policies that keep states keep them on purpose.
struct State {
  int location = 0;       ///< 0: the UAV's start (its base); i + 1: node i
  int waiting_count = 0;  ///< nodes still waiting
  int priority_sum = 0;   ///< sum of `priority` (served nodes count 0)
  double time_s = 0.0;    ///< since the start of the episode (or round)
  std::uint64_t key = 0;  ///< (location, Omega) as one integer, in [0, state_count()), when keyed()
  std::vector<std::uint8_t> priority;  ///< Omega: sp 1..4 while waiting, 0 once served (a node waits iff > 0)
  StartData start_bytes;  ///< what node i held at the start (null: the scenario's data)
  /// Node i waits iff bit i is set, while n <= kMaskedNodes (0 beyond): `priority` as bits, kept with it
  /// by the decision problem (waiting_mask_of below for a state built otherwise).
  std::uint64_t waiting_mask = 0;
};

/// The waiting nodes of a priority vector as State::waiting_mask has them.
inline std::uint64_t waiting_mask_of(std::span<const std::uint8_t> priority) {
  std::uint64_t mask = 0;
  if (priority.size() > kMaskedNodes) return mask;
  for (std::size_t node = 0; node < priority.size(); ++node) mask |= static_cast<std::uint64_t>(priority[node] != 0) << node;
  return mask;
}

/// The bit of `node` in a State::waiting_mask (0 beyond kMaskedNodes).
inline std::uint64_t waiting_bit(int node) { return node < kMaskedNodes ? std::uint64_t{1} << node : 0; }

/// Exchanges two states member by member: an episode loop swaps its state and the next one at every step,
/// and std::swap would move through a temporary State.
inline void swap(State& a, State& b) noexcept {
  std::swap(a.location, b.location);
  std::swap(a.waiting_count, b.waiting_count);
  std::swap(a.priority_sum, b.priority_sum);
  std::swap(a.time_s, b.time_s);
  std::swap(a.key, b.key);
  a.priority.swap(b.priority);
  a.start_bytes.swap(b.start_bytes);
  std::swap(a.waiting_mask, b.waiting_mask);
}

/// Calls `f(node)` for every node waiting in `state`, lowest index first.
template <class F>
inline void for_each_waiting(const State& state, F&& f) {
  const int n = static_cast<int>(state.priority.size());
  if (n <= kMaskedNodes) {
    assert(state.waiting_mask == waiting_mask_of(state.priority));  // checked in the sanitizers' builds
    for (std::uint64_t mask = state.waiting_mask; mask != 0; mask &= mask - 1) f(std::countr_zero(mask));
    return;
  }
  for (int node = 0; node < n; ++node) {
    if (state.priority[node] != 0) f(node);
  }
}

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

/// The decision problem of a scenario: nodes, speed, P(V) and the weights of eq. 5, with every distance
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
    /// node's longest upload must fit in it. Infinity: it never gives up.
    double hover_timeout_s = std::numeric_limits<double>::infinity();
    /// The UAV's battery: every node must be reachable from the base and back on a full one.
    UavBatteryParams uav_battery;
    /// The radio channel, for the shared medium's rates (the nodes' own rates are in their NodeService).
    Channel channel;
    /// The shared medium's range, m (horizontal): 0, only the node below uploads.
    double range_m = 0.0;
    /// Collection in flight (model/in_flight.hpp): the upload of the node flown to starts within this range.
    InFlightSettings in_flight;
  };

  /// Checks the configuration (at least one node, priorities 1..4, speed > 0, hover timeout > 0 and
  /// longer than any node's longest upload, every node within reach of a full battery) and precomputes
  /// the distances. Throws InputError naming the bad value (SettingError "uav.hover_timeout_s" for a
  /// timeout too short).
  explicit DecisionProblem(Config config);
  /// The problem of another UAV of a fleet: `same_nodes`'s configuration with the start (and base) at
  /// `start_m`. It shares `same_nodes`'s tables of what depends on the nodes alone (the n x n distances
  /// between them, the shared medium's neighbours), so that K UAVs hold them once; it checks what depends
  /// on the start (distances from it finite, every node within reach of a full battery), as the other
  /// constructor does.
  DecisionProblem(const DecisionProblem& same_nodes, Position start_m);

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
  /// The straight-line distance from `from_location` to node `node`.
  double distance_m(int from_location, int node) const {
    return from_location == 0
               ? start_distances_m_[node]
               : node_distances_m_[static_cast<std::size_t>(from_location - 1) * config_.nodes.size() + node];
  }
  /// The flight time from `from_location` to node `node` at speed V: distance_m / V (tabled up to
  /// kLegTableNodes nodes; the same division, so the same bits).
  double flight_s(int from_location, int node) const {
    return leg_flight_s_ != nullptr ? leg_flight_s_[leg_index(from_location, node)]
                                    : distance_m(from_location, node) / config_.speed_mps;
  }

  /// The UAV at its start, every node waiting with its scenario priority.
  State initial_state() const;
  /// The UAV at `location`, node i waiting with `priorities[i]` (1..4) or already served (0), at time 0
  /// of an episode whose nodes held `start_bytes` at its start (null: their scenario data).
  State initial_state(std::span<const int> priorities, int location = 0, StartData start_bytes = nullptr) const;

  /// Writes into `out` (reusing its storage) the state with the UAV at `location`, `time_s` into its episode,
  /// node i waiting with `priorities[i]` (0: not waiting), the nodes holding their scenario data at its start.
  void assign_state(std::span<const std::uint8_t> priorities, int location, double time_s, State& out) const;

  /// Takes `node` (waiting) out of the waiting set of `state`, the UAV staying where it is: a node the shared
  /// medium collected.
  void remove_waiting(State& state, int node) const {
    const int sp = state.priority[node];
    state.priority[node] = 0;
    state.waiting_mask &= ~waiting_bit(node);
    state.priority_sum -= sp;
    --state.waiting_count;
    if (keyed_) state.key -= sp * power_of_5_[node];
  }

  /// Whether no node waits: the end of an episode.
  static bool is_terminal(const State& state) { return state.waiting_count == 0; }
  /// Whether `node` still waits in `state`.
  static bool is_waiting(const State& state, int node) { return state.priority[node] != 0; }

  /// The state after serving `node` (which must be waiting), or failing to, `elapsed_s` after `state`:
  /// the UAV over it, its sp set to 0. Written into `next`, whose storage is reused.
  void next_state(const State& state, int node, double elapsed_s, State& next) const {
    copy_priorities(state, next);
    next.start_bytes = state.start_bytes;
    const int sp = state.priority[node];
    next.priority[node] = 0;
    next.waiting_mask = state.waiting_mask & ~waiting_bit(node);
    next.priority_sum = state.priority_sum - sp;
    next.waiting_count = state.waiting_count - 1;
    next.time_s = state.time_s + elapsed_s;
    next.key = state.key;
    if (keyed_) {
      next.key += static_cast<std::uint64_t>(node + 1 - state.location) * location_stride_;
      next.key -= sp * power_of_5_[node];
    }
    next.location = node + 1;
  }
  /// The state after serving `node` from `state`, `elapsed_s` later.
  State next_state(const State& state, int node, double elapsed_s) const {
    State next;
    next_state(state, node, elapsed_s, next);
    return next;
  }
  /// The state after the model's step to `node` (its predicted duration).
  State next_state(const State& state, int node) const { return next_state(state, node, step(state, node).leg.duration_s()); }

  /// What node `node` holds when the UAV arrives over it `arrive_s` after the start of `state`'s episode.
  double bytes_at(const State& state, int node, double arrive_s) const {
    const NodeService& s = config_.nodes[node].service;
    return s.bytes_at(state.start_bytes ? (*state.start_bytes)[node] : s.initial_bytes, arrive_s);
  }
  /// Whether every node of `state`'s episode uploads the same whatever the time: no node senses, and they
  /// held the scenario's data at its start. Then an upload is fixed_upload_bytes() in fixed_transfer_s().
  bool fixed_uploads(const State& state) const { return !time_dependent_ && !state.start_bytes; }
  /// What node `node`'s upload carries when fixed_uploads(): the bytes of its scenario data.
  double fixed_upload_bytes(int node) const { return fixed_upload_bytes_[node]; }
  /// Their transfer, NodeService::transfer_s, computed once.
  double fixed_transfer_s(int node) const { return fixed_transfer_s_[node]; }
  /// What node `node`'s upload carries when the UAV arrives over it `arrive_s` after the start of
  /// `state`'s episode: the whole bytes it holds then.
  double upload_bytes_at(const State& state, int node, double arrive_s) const {
    if (fixed_uploads(state)) return fixed_upload_bytes_[node];  // the same, computed once
    return NodeService::upload_bytes(bytes_at(state, node, arrive_s));
  }
  /// The service time of `node` for a UAV arriving over it `arrive_s` after the start of `state`'s episode
  /// (with collection in flight, after a flight from the state's location).
  double service_time_s(const State& state, int node, double arrive_s) const {
    if (collects_in_flight()) return in_flight_upload_of(state, state.location, node, arrive_s).hover_s;
    if (fixed_uploads(state)) return fixed_hover_s_[node];
    return config_.nodes[node].service.upload_time_s(upload_bytes_at(state, node, arrive_s));
  }

  /// Whether the upload of the node flown to starts in flight (radio.in_flight_range_m > 0).
  bool collects_in_flight() const { return config_.in_flight.enabled(); }
  /// Collection in flight: the upload of `node` to a UAV flying to it from `from_location`, arriving
  /// `arrive_s` after the start of `state`'s episode: it carries what the node holds when it starts.
  InFlightUpload in_flight_upload_of(const State& state, int from_location, int node, double arrive_s) const {
    const double distance_m = this->distance_m(from_location, node);
    const double lead_s = in_flight_lead_s(distance_m);
    const NodeService& service = config_.nodes[node].service;
    return in_flight_upload(config_.channel, config_.in_flight, distance_m, config_.speed_mps,
                            upload_bytes_at(state, node, arrive_s - lead_s), service.latency_s);
  }
  /// Collection in flight: how long before the arrival the upload starts on a flight of `distance_m`.
  double in_flight_lead_s(double distance_m) const {
    return distance_m / config_.speed_mps - in_flight_start_s(config_.in_flight, distance_m, config_.speed_mps);
  }

  /// The leg from `state`'s location to `node`, with the service time at the arrival: the exact step (with
  /// the shared medium, the hover over every node it collects there: shared_hover()).
  Leg leg(const State& state, int node) const {
    const double flight_s = this->flight_s(state.location, node);
    if (shares_medium()) return make_leg(state.location, node, predicted_shared_hover(state, node, flight_s).hover_s);
    return make_leg(state.location, node, service_time_s(state, node, state.time_s + flight_s));
  }
  /// The leg from `from_location` to `node` with the node's service time as it would be at the start of
  /// `plan_start` (a planner's fixed-service approximation; exact when fixed_service()).
  Leg leg_at_plan_start(const State& plan_start, int from_location, int node) const {
    if (collects_in_flight()) {
      const double distance_m = this->distance_m(from_location, node);
      const InFlightUpload upload =
          in_flight_upload(config_.channel, config_.in_flight, distance_m, config_.speed_mps,
                           upload_bytes_at(plan_start, node, plan_start.time_s), config_.nodes[node].service.latency_s);
      return make_leg(from_location, node, upload.hover_s);
    }
    return make_leg(from_location, node, service_time_s(plan_start, node, plan_start.time_s));
  }
  /// Whether no node senses: then no service time depends on the time (only on the data at the start).
  bool fixed_service() const { return !time_dependent_; }

  /// The flight from `location` back to the base (the start): no hover. Rounds end with it, and the UAV
  /// takes it when its battery would not see it through the next step.
  const Leg& home_leg(int location) const { return home_legs_[location]; }

  /// What the UAV's battery must still hold before it flies from `state`'s location to `node`: the flight
  /// there, the longest hover it may need (the hover timeout, or the node's predicted service time when the
  /// UAV never gives up) and the flight home from the node. The UAV never takes a step that could strand it.
  double energy_to_serve_and_return_j(const State& state, int node) const {
    // Tabled when it depends on the leg alone: a hover timeout, or the service time of the scenario's data.
    if (serve_and_return_j_ != nullptr && (!hover_budget_is_service_ || !state.start_bytes)) {
      return serve_and_return_j_[leg_index(state.location, node)];
    }
    return serve_and_return_j(state, node);
  }
  /// Whether the UAV, with `battery` as it is, must fly home and swap its battery before the step from
  /// `state` to `node`: when the step could strand it (energy_to_serve_and_return_j). Then it flies
  /// home_leg(state.location), stays landed uav_battery().swap_time_s, and flies to the node from the base
  /// (location 0) on a full battery. The one rule both worlds follow.
  bool needs_swap_before(const State& state, int node, const UavBattery& battery) const {
    return !battery.can_spend(energy_to_serve_and_return_j(state, node));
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

  /// Eq. 5 generalised to a step that served nodes of priorities adding up to `served_priority` and left
  /// `other_waiting_priority` waiting (the shared medium's step; also a fleet's, whose waiting term counts
  /// every node of the pool still waiting).
  double revenue_of(int served_priority, int other_waiting_priority, double elapsed_s, double energy_j) const {
    return uavsim::revenue(config_.weights, served_priority, other_waiting_priority, elapsed_s, energy_j);
  }

  /// The model's prediction for serving `node` from `state` (with the shared medium, the nodes collected in
  /// range count in the revenue as served).
  StepOutcome step(const State& state, int node) const {
    if (shares_medium()) {
      const double flight_s = this->flight_s(state.location, node);
      const SharedHover hover = predicted_shared_hover(state, node, flight_s);
      const Leg l = make_leg(state.location, node, hover.hover_s);
      const int served = state.priority[node] + hover.collected_priority;
      return {l, revenue_of(served, state.priority_sum - served, l.duration_s(), l.energy_j)};
    }
    const Leg l = leg(state, node);
    return {l, revenue(state, node, l.duration_s(), l.energy_j)};
  }

  /// Whether the UAV collects from nodes in range of the one it hovers over (radio.range_m > 0).
  bool shares_medium() const { return config_.range_m > 0.0; }
  /// The shared medium's range, m.
  double range_m() const { return config_.range_m; }
  /// The other nodes within range of node `node`, nearest first (ties: lowest index), with their rates from
  /// above it (empty without the shared medium).
  std::span<const RangeNeighbour> in_range(int node) const {
    return tables_->in_range.empty() ? std::span<const RangeNeighbour>()
                                     : std::span<const RangeNeighbour>(tables_->in_range[node]);
  }
  /// The capacity of the UAV's receiver, bit/s: the channel's rate right below it.
  double receiver_rate_bps() const { return config_.channel.rate_below_bps(); }

  /// A hover with the shared medium: how long it lasts, and when the node below is served.
  struct SharedHover {
    double target_s = 0.0;       ///< from the arrival to the end of the upload of the node below
    double hover_s = 0.0;        ///< from the arrival to the end of the last upload
    int collected_priority = 0;  ///< sum of the sp (in the state) of the nodes collected in range
  };
  /// The hover over `node`, the UAV arriving `arrive_s` after the start of `state`'s episode, with the
  /// `candidates` (nodes within range of it, waiting, nearest first: range_candidates()): each is taken, in
  /// that order, if every upload of the hover, its own included, still ends within the hover timeout when
  /// they all share the receiver (shared_upload_ends). Fills `collected` with the candidates taken (bytes,
  /// ends from the arrival) and returns the hover. The simulation decides its hover with this same rule.
  SharedHover shared_hover(const State& state, int node, double arrive_s, std::span<const int> candidates,
                           std::vector<RangeCollection>& collected) const;
  /// The nodes waiting in `state` within range of `node` (other than it), nearest first.
  void range_candidates(const State& state, int node, std::vector<int>& out) const {
    out.clear();
    for (const RangeNeighbour& n : in_range(node)) {
      if (state.priority[n.node] != 0) out.push_back(n.node);
    }
  }
  /// The hover over `node` after a flight of `flight_s` from `state`, with every candidate waiting in `state`.
  SharedHover predicted_shared_hover(const State& state, int node, double flight_s,
                                     std::vector<RangeCollection>* collected = nullptr) const;

  /// Whether states carry an integer key (n <= kMaxKeyedNodes): what tabular learners index by.
  bool keyed() const { return keyed_; }
  /// Number of distinct keys: (n + 1) locations times 5^n priority vectors (when keyed()).
  std::uint64_t state_count() const { return location_stride_ * static_cast<std::uint64_t>(node_count() + 1); }

 private:
  Leg make_leg(int from_location, int node, double hover_s) const {
    Leg l;
    l.distance_m = distance_m(from_location, node);
    l.flight_s = flight_s(from_location, node);
    l.hover_s = hover_s;
    l.energy_j = energy_j(l.flight_s, l.hover_s);
    return l;
  }

  // What depends on the nodes (and the speed, the radio) alone, not on the start: shared by the problems
  // of a fleet's UAVs, read-only once built.
  struct NodeTables {
    std::vector<double> distances_m;  // n x n, row = from node
    std::vector<std::vector<RangeNeighbour>> in_range;  // per node, with the shared medium
  };
  void check_leg(int from_location, int node, double distance_m) const;  // finite distance, time and energy
  void build_start_distances();  // start_distances_m_, each checked
  void build_home_legs();        // home_legs_, then the check that a full battery reaches every node
  void build_keys();             // keyed_, power_of_5_, location_stride_
  void build_leg_tables();       // leg_tables_ (after the home legs), up to kLegTableNodes nodes
  /// Where the leg from `from_location` to `node` is in a leg table.
  std::size_t leg_index(int from_location, int node) const {
    return static_cast<std::size_t>(from_location) * config_.nodes.size() + node;
  }
  /// next.priority = state.priority. Once the sizes agree (every step after an episode's first), 4 to 16
  /// bytes (a tabular learner's states) are copied as two words that overlap: the vector's assignment
  /// calls memmove through the PLT, and a loop over the bytes takes as many instructions.
  static void copy_priorities(const State& state, State& next) {
    const std::size_t n = state.priority.size();
    if (next.priority.size() != n) {
      next.priority = state.priority;
      return;
    }
    const std::uint8_t* from = state.priority.data();
    std::uint8_t* to = next.priority.data();
    if (n >= 8 && n <= 16) {
      copy_word<std::uint64_t>(from, to);
      copy_word<std::uint64_t>(from + n - 8, to + n - 8);
    } else if (n >= 4 && n < 8) {
      copy_word<std::uint32_t>(from, to);
      copy_word<std::uint32_t>(from + n - 4, to + n - 4);
    } else {
      std::memcpy(to, from, n);
    }
  }
  template <class Word>
  static void copy_word(const std::uint8_t* from, std::uint8_t* to) {
    Word w;
    std::memcpy(&w, from, sizeof w);
    std::memcpy(to, &w, sizeof w);
  }
  /// energy_to_serve_and_return_j computed: the flight there, the hover budget, the flight home.
  double serve_and_return_j(const State& state, int node) const {
    const double flight_s = this->flight_s(state.location, node);
    const double hover_budget_s = hover_budget_is_service_ ? service_time_s(state, node, state.time_s + flight_s)
                                                           : config_.hover_timeout_s;
    return energy_j(flight_s, hover_budget_s) + home_leg(node + 1).energy_j;
  }

  Config config_;
  double flight_power_w_;
  double hover_power_w_;
  std::vector<double> start_distances_m_;  // n: from the start (location 0)
  std::shared_ptr<const NodeTables> tables_;
  const double* node_distances_m_ = nullptr;  // tables_->distances_m.data(): the hot path's one load
  std::vector<double> fixed_hover_s_;  // per node: the upload of its scenario data at time 0
  std::vector<double> fixed_upload_bytes_;  // per node: the bytes of that upload
  std::vector<double> fixed_transfer_s_;    // per node: their transfer after the latency, as SimGrid's clock carries it
  std::vector<Leg> home_legs_;         // n + 1: from each location to the base (weighed before every step)
  // Per leg, (n + 1) x n from each location to each node (leg_index), up to kLegTableNodes nodes: what every
  // decision reads. Shared by copies of this problem, read-only once built.
  struct LegTables {
    std::vector<double> flight_s;            // distance_m / V
    std::vector<double> serve_and_return_j;  // energy_to_serve_and_return_j, where it depends on the leg alone
  };
  std::shared_ptr<const LegTables> leg_tables_;
  const double* leg_flight_s_ = nullptr;       // leg_tables_->flight_s.data(), or null: computed
  const double* serve_and_return_j_ = nullptr; // leg_tables_->serve_and_return_j.data(), or null: computed
  bool hover_budget_is_service_ = false;       // no hover timeout: the UAV must hold enough for the service time
  bool time_dependent_ = false;        // some node senses: service times depend on the arrival time
  bool keyed_;
  std::uint64_t location_stride_ = 0;     // 5^n
  std::vector<std::uint64_t> power_of_5_; // 5^i
};

}  // namespace uavsim
