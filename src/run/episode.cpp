#include "uavsim/run/episode.hpp"

#include <utility>

#include "uavsim/run/model_world.hpp"
#include "uavsim/common/stop_request.hpp"

namespace uavsim {

// THE episode loop. It is compiled twice: for any World (the simulation's, through the virtual interface)
// and for the ModelWorld, whose final, inline visit() the compiler folds into the loop.
template <class AnyWorld>
void EpisodeRunner::run_in(Policy& policy, AnyWorld& world, const EpisodeContext& context, bool record_legs,
                           const State& initial, bool reset, EpisodeResult& out) const {
  out.totals = EpisodeTotals{};
  out.order.resize(n_);  // written by index below, then cut to the decisions made
  out.legs.clear();
  out.cut_short = false;

  if (reset) world.reset();
  const double start_s = record_legs ? world.now_s() : 0.0;
  // The two states, by pointer: a step writes the next state into the other slot, then the two pointers
  // trade places (three moves, where swapping the States member by member costs about forty instructions).
  State* state = &out.state;
  State* next = &out.next;
  *state = initial;  // the priority vectors keep their storage from the previous episode
  double discount = 1.0;
  policy.begin_episode(context);
  while (!DecisionProblem::is_terminal(*state) &&
         (context.max_decisions <= 0 || out.totals.decisions < context.max_decisions)) {
    if (stoppable_ && stop_requested()) {  // SIGINT: the episode ends here, cut short (one relaxed load a decision)
      out.cut_short = true;
      break;
    }
    // Recorded episodes (evaluations, rounds) time each decision; training episodes are not slowed by it.
    double decision_wall_s = 0.0;
    const int node = checked_choice(policy, *state, n_, record_legs, decision_wall_s);
    const double depart_s = record_legs ? world.now_s() - start_s : 0.0;
    const StepResult step = take_step(problem_, world, *state, node, *next);
    const Transition transition{*state, node, step.revenue, *next, step.end};
    policy.observe(transition);
    if (context.learning) policy.learn(transition);

    out.order[out.totals.decisions] = node;
    add_step(out.totals, discount, gamma_, step.visit, step.revenue, step.end == ServiceEnd::served);
    if (record_legs) {
      out.legs.push_back(leg_record(out.totals.decisions, *state, node, problem_.node(node).position_m, depart_s,
                                    step.visit, step.revenue, decision_wall_s));
    }
    std::swap(state, next);
  }
  if (state != &out.state) swap(out.state, out.next);  // out.state: where the episode ended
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
