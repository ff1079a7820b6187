#include "uavsim/run/fleet_episode.hpp"

#include <utility>

#include "uavsim/run/episode.hpp"
#include "uavsim/common/stop_request.hpp"

namespace uavsim {

void run_fleet_episode(const DecisionProblem& problem, double gamma, int uav, ClaimBoard& board, Policy& policy,
                       World& world, const EpisodeContext& context, double episode_start_s, bool record_legs,
                       FleetEpisodeResult& out) {
  out.totals = EpisodeTotals{};
  out.order.clear();
  out.legs.clear();
  out.collected_in_range = 0;
  out.cut_short = false;
  State& state = out.state;
  State& next = out.next;
  board.view(problem, uav, 0, world.now_s() - episode_start_s, state);
  double discount = 1.0;
  policy.begin_episode(context);
  while (!DecisionProblem::is_terminal(state) &&
         (context.max_decisions <= 0 || out.totals.decisions < context.max_decisions)) {
    if (stop_requested()) {  // SIGINT: the episode ends here, cut short
      out.cut_short = true;
      break;
    }
    double decision_wall_s = 0.0;
    const int node = checked_choice(policy, state, problem.node_count(), record_legs, decision_wall_s);
    board.claim(uav, node);
    const int pool_priority = board.pool_priority_sum();  // at departure: what the step's waiting term charges
    const double depart_s = world.now_s() - episode_start_s;
    const Visit visit = world.visit(state, node);
    const double elapsed_s = visit.elapsed_s();
    const bool served = visit.failure == ServiceFailure::none;

    const int sp = state.priority[node];
    int range_priority = 0;
    board.finish(uav, node);
    for (const RangeCollection& c : visit.range) {
      if (c.collected) {
        range_priority += state.priority[c.node];
        board.finish(uav, c.node);
        ++out.collected_in_range;
      } else {
        board.release(uav, c.node);
      }
    }
    const double revenue =
        problem.revenue_of((served ? sp : 0) + range_priority, pool_priority - sp - range_priority, elapsed_s, visit.energy_j);
    board.view(problem, uav, node + 1, world.now_s() - episode_start_s, next);
    const Transition transition{state, node, revenue, next, served ? ServiceEnd::served : ServiceEnd::failed};
    policy.observe(transition);
    if (context.learning) policy.learn(transition);

    out.order.push_back(node);
    add_step(out.totals, discount, gamma, visit, revenue, served);
    if (record_legs) {
      LegRecord& leg = out.legs.emplace_back(leg_record(out.totals.decisions, state, node, problem.node(node).position_m,
                                                        depart_s, visit, revenue, decision_wall_s));
      leg.uav = uav;
    }
    swap(state, next);  // uavsim::swap(State&, State&)
  }
  policy.end_episode();
}

}  // namespace uavsim
