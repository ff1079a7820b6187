#pragma once
// One episode: from the initial state, the policy picks, the world carries it out and measures, and the
// revenue is computed from what was measured; until no node waits. The same loop serves training,
// evaluation, the simulation and the offline model.

#include <vector>

#include "uavsim/model/decision_problem.hpp"
#include "uavsim/policy/policy.hpp"
#include "uavsim/run/recorder.hpp"
#include "uavsim/run/world.hpp"

namespace uavsim {

class ModelWorld;

/// What one step of an episode did: the world's visit and the revenue computed from what it measured.
struct StepResult {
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
  StepResult step;
  step.visit = world.visit(state, node);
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

/// What one episode produced. Reused from episode to episode, so its vectors stop allocating.
struct EpisodeResult {
  EpisodeTotals totals;  ///< revenue, return, energy, distance, duration
  std::vector<int> order;       ///< 0-based nodes in service order
  std::vector<LegRecord> legs;  ///< filled only when asked for
  State state;  ///< where the episode ended (the loop's storage: reused, so that steps do not allocate)
  State next;   ///< the loop's other state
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

 private:
  template <class AnyWorld>
  void run_in(Policy& policy, AnyWorld& world, const EpisodeContext& context, bool record_legs, const State& initial,
              bool reset, EpisodeResult& out) const;

  const DecisionProblem& problem_;
  int n_;
  double gamma_;
  State initial_;  // the scenario's initial state, built once
};

}  // namespace uavsim
