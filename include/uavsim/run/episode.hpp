#pragma once
// One episode: from the initial state, the policy picks, the world carries it out and measures, and the
// revenue is computed from what was measured; until no node waits. The same loop serves training,
// evaluation, the simulation and the offline model.

#include <chrono>
#include <string>
#include <vector>

#include "uavsim/common/errors.hpp"

#include "uavsim/model/decision_problem.hpp"
#include "uavsim/policy/policy.hpp"
#include "uavsim/run/recorder.hpp"
#include "uavsim/run/world.hpp"

namespace uavsim {

class ModelWorld;

/// What one step of an episode did: the world's visit and the revenue computed from what it measured.
struct StepResult {
  /// The step of the Visit `make_visit()` returns, built in place (it holds a vector). A constructor, not an
  /// aggregate's braces: for those GCC zeroes the whole result first (`rep stosq`, dearer from 16 quadwords
  /// on: docs/radio.md, "Speed"), then lets the world write its Visit.
  template <class MakeVisit>
  explicit StepResult(MakeVisit&& make_visit) : visit(make_visit()) {}
  StepResult() = default;  ///< an empty step (a step kept across calls: python/bindings.cpp)

  Visit visit;           ///< flight, hover, energy and whether the node was served, as the world measured them
  double revenue = 0.0;  ///< R of the step (eq. 5), from the measured time and energy
  ServiceEnd end = ServiceEnd::served;  ///< served, or failed (the upload failed or timed out)
};

/// One step of an episode, as the episode loop takes it: `world` carries out the visit from `state` to
/// `node` (which must be waiting), the revenue is eq. 5 over what the world measured (served priority 0 for
/// a failed visit; with the shared medium, the nodes collected in range count as served and leave the
/// waiting set too), and the state after it is written into `next` (its storage reused). The one step of
/// every loop and of the Python module's environments (python/), so that none computes a step of its own.
template <class AnyWorld>
inline StepResult take_step(const DecisionProblem& problem, AnyWorld& world, const State& state, int node, State& next) {
  StepResult step([&] { return world.visit(state, node); });
  const double elapsed_s = step.visit.elapsed_s();
  step.end = step.visit.failure == ServiceFailure::none ? ServiceEnd::served : ServiceEnd::failed;
  if (step.visit.range.empty()) {
    step.revenue = problem.revenue(state, node, elapsed_s, step.visit.energy_j, step.end);
  } else {
    // The shared medium's uploads in range are served in the same step (decision_problem.hpp).
    int range_priority = 0;
    for (const RangeCollection& c : step.visit.range) range_priority += c.collected ? state.priority[c.node] : 0;
    const int sp = step.end == ServiceEnd::served ? state.priority[node] : 0;
    step.revenue = problem.revenue_of(sp + range_priority, state.priority_sum - state.priority[node] - range_priority,
                                      elapsed_s, step.visit.energy_j);
  }
  problem.next_state(state, node, elapsed_s, next);
  for (const RangeCollection& c : step.visit.range) {
    if (c.collected) problem.remove_waiting(next, c.node);
  }
  return step;
}

/// The policy's choice in `state`, timed when `timed` (into decision_wall_s; else 0). Throws InputError if
/// the node is not waiting: a policy's error, which no loop may carry out.
inline int checked_choice(Policy& policy, const State& state, int node_count, bool timed, double& decision_wall_s) {
  const auto start = timed ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
  const int node = policy.choose(state);
  decision_wall_s = timed ? std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() : 0.0;
  if (node < 0 || node >= node_count || !DecisionProblem::is_waiting(state, node)) {
    throw InputError("policy chose node " + std::to_string(node + 1) + ", which is not waiting to be served");
  }
  return node;
}

/// Adds one step to an episode's totals: its revenue, discounted by `discount` (which it then advances by
/// gamma), and what the world measured of the visit. The one place the totals grow, for one UAV and a fleet.
inline void add_step(EpisodeTotals& t, double& discount, double gamma, const Visit& visit, double revenue, bool served) {
  t.revenue += revenue;
  t.discounted_return += discount * revenue;
  discount *= gamma;
  t.energy_j += visit.energy_j;
  t.distance_m += visit.distance_m;
  t.duration_s += visit.elapsed_s();
  ++t.decisions;
  if (!served) ++t.failures;
  t.battery_swaps += visit.battery_swaps;
}

/// The trajectory record of a step (its `uav` left 0): leg `leg_number` from `from` to `node` at `to_m`,
/// departing `depart_s` after the episode's start.
inline LegRecord leg_record(int leg_number, const State& from, int node, Position to_m, double depart_s,
                            const Visit& visit, double revenue, double decision_wall_s) {
  LegRecord leg;
  leg.leg = leg_number;
  leg.from_location = from.location;
  leg.node = node;
  leg.to_m = to_m;
  leg.depart_s = depart_s;
  leg.arrive_s = depart_s + visit.flight_s + visit.ground_s;
  leg.service_end_s = leg.arrive_s + visit.hover_s;
  leg.target_end_s = leg.arrive_s + visit.target_end_s();
  leg.distance_m = visit.distance_m;
  leg.energy_j = visit.energy_j;
  leg.revenue = revenue;
  leg.reported_residual_j = visit.reported_residual_j;
  leg.failure = visit.failure;
  leg.battery_swaps = visit.battery_swaps;
  leg.uploaded_bytes = visit.uploaded_bytes;
  leg.decision_wall_s = decision_wall_s;
  leg.range = visit.range;
  leg.upload_los = visit.upload_los;
  leg.upload_start_s = leg.arrive_s - visit.upload_lead_s;
  leg.upload_end_s = std::isnan(visit.in_flight_end_s) ? leg.target_end_s : leg.arrive_s + visit.in_flight_end_s;
  leg.in_flight_bytes = visit.in_flight_bytes;
  return leg;
}

/// What one episode produced. Reused from episode to episode, so its vectors stop allocating.
struct EpisodeResult {
  EpisodeTotals totals;  ///< revenue, return, energy, distance, duration
  std::vector<int> order;       ///< 0-based nodes in service order
  std::vector<LegRecord> legs;  ///< filled only when asked for
  State state;  ///< where the episode ended (the loop's storage: reused, so that steps do not allocate)
  State next;   ///< the loop's other state
  bool cut_short = false;  ///< ended before its end by a stop request (stop_request.hpp): not to be recorded
};

/// The episode loop, shared by training, evaluation and every world.
class EpisodeRunner {
 public:
  /// Episodes of `problem`, discounting the return by `gamma`.
  EpisodeRunner(const DecisionProblem& problem, double gamma)
      : problem_(problem), n_(problem.node_count()), gamma_(gamma), initial_(problem.initial_state()) {}

  /// Runs one episode of `policy` in `world` from the scenario's initial state. Throws InputError if the
  /// policy picks a node that is not waiting.
  void run(Policy& policy, World& world, const EpisodeContext& context, bool record_legs, EpisodeResult& out) const;
  /// The same loop compiled for the model world, whose visits the compiler inlines: the offline trainer's.
  void run(Policy& policy, ModelWorld& world, const EpisodeContext& context, bool record_legs,
           EpisodeResult& out) const;
  /// One round of continuous operation (the rounds mode): from `initial`, in the world as it is (no reset),
  /// with every leg recorded (times from the round's start).
  void run_round(Policy& policy, World& world, const EpisodeContext& context, const State& initial,
                 EpisodeResult& out) const;
  /// A training episode in the model world from `initial` instead of the scenario's initial state (the
  /// rounds mode's replanning).
  void run_from(Policy& policy, ModelWorld& world, const EpisodeContext& context, const State& initial,
                EpisodeResult& out) const;

  /// This runner's episodes run to their end whatever a stop request says (stop_request.hpp): for episodes
  /// that are short and whose values are results (the ddqn trainer's validations, after a stop too).
  void ignore_stop_requests() { stoppable_ = false; }

 private:
  template <class AnyWorld>
  void run_in(Policy& policy, AnyWorld& world, const EpisodeContext& context, bool record_legs, const State& initial,
              bool reset, EpisodeResult& out) const;

  const DecisionProblem& problem_;
  int n_;
  double gamma_;
  State initial_;  // the scenario's initial state, built once
  bool stoppable_ = true;
};

}  // namespace uavsim
