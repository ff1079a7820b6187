#include "uavsim/run/episode.hpp"

#include <chrono>
#include <string>
#include <utility>

#include "uavsim/common/errors.hpp"
#include "uavsim/run/model_world.hpp"

namespace uavsim {

// THE episode loop. It is compiled twice: for any World (the simulation's, through the virtual interface)
// and for the ModelWorld, whose final, inline visit() the compiler folds into the loop.
template <class AnyWorld>
void EpisodeRunner::run_in(Policy& policy, AnyWorld& world, const EpisodeContext& context, bool record_legs,
                           const State& initial, bool reset, EpisodeResult& out) const {
  out.totals = EpisodeTotals{};
  out.order.resize(n_);  // written by index below, then cut to the decisions made
  out.legs.clear();

  if (reset) world.reset();
  const double start_s = record_legs ? world.now_s() : 0.0;
  State& state = out.state;
  State& next = out.next;
  state = initial;  // the priority vectors keep their storage from the previous episode
  double discount = 1.0;
  policy.begin_episode(context);
  while (!DecisionProblem::is_terminal(state) &&
         (context.max_decisions <= 0 || out.totals.decisions < context.max_decisions)) {
    // Recorded episodes (evaluations, rounds) time each decision; training episodes are not slowed by it.
    const auto choose_start = record_legs ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
    const int node = policy.choose(state);
    const double decision_wall_s =
        record_legs ? std::chrono::duration<double>(std::chrono::steady_clock::now() - choose_start).count() : 0.0;
    if (node < 0 || node >= n_ || !DecisionProblem::is_waiting(state, node)) {
      throw InputError("policy chose node " + std::to_string(node + 1) + ", which is not waiting to be served");
    }
    const double depart_s = record_legs ? world.now_s() - start_s : 0.0;
    const StepResult step = take_step(problem_, world, state, node, next);
    const Visit& visit = step.visit;
    const double elapsed_s = visit.elapsed_s();
    const bool served = step.end == ServiceEnd::served;
    const double revenue = step.revenue;
    const Transition transition{state, node, revenue, next, step.end};
    policy.observe(transition);
    if (context.learning) policy.learn(transition);

    EpisodeTotals& t = out.totals;
    t.revenue += revenue;
    t.discounted_return += discount * revenue;
    discount *= gamma_;
    t.energy_j += visit.energy_j;
    t.distance_m += visit.distance_m;
    t.duration_s += elapsed_s;
    out.order[t.decisions] = node;
    ++t.decisions;
    if (!served) ++t.failures;
    t.battery_swaps += visit.battery_swaps;
    if (record_legs) {
      LegRecord& leg = out.legs.emplace_back();
      leg.leg = t.decisions;
      leg.from_location = state.location;
      leg.node = node;
      leg.to_m = problem_.node(node).position_m;
      leg.depart_s = depart_s;
      leg.arrive_s = depart_s + visit.flight_s + visit.ground_s;
      leg.service_end_s = leg.arrive_s + visit.hover_s;
      leg.distance_m = visit.distance_m;
      leg.energy_j = visit.energy_j;
      leg.revenue = revenue;
      leg.reported_residual_j = visit.reported_residual_j;
      leg.failure = visit.failure;
      leg.battery_swaps = visit.battery_swaps;
      leg.uploaded_bytes = visit.uploaded_bytes;
      leg.decision_wall_s = decision_wall_s;
      leg.target_end_s = leg.arrive_s + visit.target_end_s();
      leg.range = visit.range;
    }
    std::swap(state, next);
  }
  out.order.resize(out.totals.decisions);
  policy.end_episode();
}

void EpisodeRunner::run(Policy& policy, World& world, const EpisodeContext& context, bool record_legs,
                        EpisodeResult& out) const {
  run_in(policy, world, context, record_legs, initial_, true, out);
}

void EpisodeRunner::run(Policy& policy, ModelWorld& world, const EpisodeContext& context, bool record_legs,
                        EpisodeResult& out) const {
  run_in(policy, world, context, record_legs, initial_, true, out);
}

void EpisodeRunner::run_from(Policy& policy, ModelWorld& world, const EpisodeContext& context, const State& initial,
                             EpisodeResult& out) const {
  run_in(policy, world, context, false, initial, true, out);
}

void EpisodeRunner::run_round(Policy& policy, World& world, const EpisodeContext& context, const State& initial,
                              EpisodeResult& out) const {
  run_in(policy, world, context, true, initial, false, out);
}

}  // namespace uavsim
