#include "uavsim/run/fleet_episode.hpp"

#include <chrono>
#include <string>
#include <utility>

#include "uavsim/common/errors.hpp"

namespace uavsim {

void run_fleet_episode(const DecisionProblem& problem, double gamma, int uav, ClaimBoard& board, Policy& policy,
                       World& world, const EpisodeContext& context, double episode_start_s, bool record_legs,
                       FleetEpisodeResult& out) {
  out.totals = EpisodeTotals{};
  out.order.clear();
  out.legs.clear();
  out.collected_in_range = 0;
  State& state = out.state;
  State& next = out.next;
  board.view(problem, uav, 0, world.now_s() - episode_start_s, state);
  double discount = 1.0;
  policy.begin_episode(context);
  while (!DecisionProblem::is_terminal(state) &&
         (context.max_decisions <= 0 || out.totals.decisions < context.max_decisions)) {
    const auto choose_start = record_legs ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
    const int node = policy.choose(state);
    const double decision_wall_s =
        record_legs ? std::chrono::duration<double>(std::chrono::steady_clock::now() - choose_start).count() : 0.0;
    if (node < 0 || node >= problem.node_count() || !DecisionProblem::is_waiting(state, node)) {
      throw InputError("policy chose node " + std::to_string(node + 1) + ", which is not waiting to be served");
    }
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

    EpisodeTotals& t = out.totals;
    t.revenue += revenue;
    t.discounted_return += discount * revenue;
    discount *= gamma;
    t.energy_j += visit.energy_j;
    t.distance_m += visit.distance_m;
    t.duration_s += elapsed_s;
    out.order.push_back(node);
    ++t.decisions;
    if (!served) ++t.failures;
    t.battery_swaps += visit.battery_swaps;
    if (record_legs) {
      LegRecord& leg = out.legs.emplace_back();
      leg.leg = t.decisions;
      leg.uav = uav;
      leg.from_location = state.location;
      leg.node = node;
      leg.to_m = problem.node(node).position_m;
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
    }
    std::swap(state, next);
  }
  policy.end_episode();
}

}  // namespace uavsim
