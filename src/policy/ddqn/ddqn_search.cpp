// ddqn's search ([ddqn] search_width = K > 1): the tour of a plan, guided by the network.
//
//   1. The root's Q-values (averaged over the views, as a decision is) rank the nodes the plan covers; the
//      K best (all of them if fewer) are the first nodes of K rollouts.
//   2. Each rollout serves its first node, then decodes greedily, as the K = 1 policy flies (the first
//      rollout is its tour), in the decision problem's model of the states (DecisionProblem::next_state).
//   3. Every rollout's tour is valued exactly on the tour problem (tour_return), as is the warm start when
//      the plan replans; ils's local search (polish_tour, RVND) improves the ceil(K / 4) best, and the best
//      of those gets ceil(m / 20) ILS iterations. A polish never makes a tour worse.
//
// The candidate view ([ddqn] search_candidates = C, 60 by default: the shipped model's largest training
// layout): every network decision of steps 1 and 2 in a state of more than C waiting nodes scores only the C
// nearest the UAV, their features those of the whole state (DdqnPolicy::keep_candidates). A forward pass's
// attention then costs C^2 instead of m^2: at 1000 nodes the first rollout took 0.16 s instead of 2.3 s
// (docs/model.md). Only the network's input is limited: the rollouts serve the true states, and steps 2
// and 3 see whole tours valued exactly.
//
// The time limit (the run's budget's share, TourFollower) is checked between rollouts and by the polish: the
// first rollout is always made, so a plan takes at least one rollout's time. With no limit the plan depends
// only on the model, the state and the policy's generator (the polish's draws).

#include <algorithm>
#include <chrono>
#include <numeric>
#include <utility>
#include <vector>

#include "uavsim/plan/ils.hpp"
#include "uavsim/policy/ddqn/ddqn_policy.hpp"

namespace uavsim {

PlannedTour DdqnPolicy::plan(const PlanRequest& request) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  const auto elapsed_s = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  const bool limited = request.time_limit_s > 0.0;
  const TourProblem& p = request.problem;
  const int m = p.node_count;
  PlannedTour out;
  if (m == 0) return out;
  const DecisionProblem& problem = features_->problem();
  // The network's decisions in this plan see the candidate view (DdqnSearch::candidates); the tours are
  // still made and valued on the whole problem.
  candidate_limit_ = search_.candidates;

  // The state the rollouts start from: the request's, with only the nodes planned for waiting (a fleet's
  // shared pool plans over a share of them).
  std::vector<int> node_to_local(static_cast<std::size_t>(problem.node_count()), -1);
  for (int i = 0; i < m; ++i) node_to_local[request.local_to_node[i]] = i;
  State root = request.state;
  for_each_waiting(request.state, [&](int node) {
    if (node_to_local[node] < 0) problem.remove_waiting(root, node);
  });

  // The first nodes: the root's K best by Q, ties to the lower index (as a decision's).
  std::vector<int> first;
  {
    const std::span<const float> q = decision_values(root);
    std::vector<int> rank(q.size());
    std::iota(rank.begin(), rank.end(), 0);
    const std::size_t width = std::min<std::size_t>(static_cast<std::size_t>(search_.width), rank.size());
    std::partial_sort(rank.begin(), rank.begin() + static_cast<long>(width), rank.end(),
                      [&](int a, int b) { return q[a] > q[b] || (q[a] == q[b] && a < b); });
    for (std::size_t k = 0; k < width; ++k) first.push_back(nodes_[rank[k]]);
  }

  // Every rollout's tour and its exact return.
  std::vector<std::pair<double, std::vector<int>>> tours;
  std::vector<int> order;
  State state, next;
  for (std::size_t k = 0; k < first.size(); ++k) {
    if (k > 0 && limited && elapsed_s() >= request.time_limit_s) {
      out.time_limit_hit = true;
      break;
    }
    order.clear();
    int node = first[k];
    problem.next_state(root, node, problem.step(root, node).leg.duration_s(), state);
    order.push_back(node_to_local[node]);
    // The first rollout decides on the views' mean, as the K = 1 policy does; the others each on one view,
    // in turn (POMO's augmentations, at one forward pass a step instead of one per view).
    const int view = k > 0 ? static_cast<int>(k % static_cast<std::size_t>(views_)) : -1;
    while (!DecisionProblem::is_terminal(state)) {
      node = greedy_choice(state, view);
      problem.next_state(state, node, problem.step(state, node).leg.duration_s(), next);
      swap(state, next);  // uavsim::swap(State&, State&): member by member, no temporary State
      order.push_back(node_to_local[node]);
    }
    ++rollouts_;
    tours.emplace_back(tour_return(p, order), order);
  }
  if (!request.warm_start.empty()) {
    tours.emplace_back(tour_return(p, request.warm_start),
                       std::vector<int>(request.warm_start.begin(), request.warm_start.end()));
  }
  // The best first (a stable order: ties keep the rollouts' order).
  std::stable_sort(tours.begin(), tours.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  last_rollout_return_ = tours.front().first;
  candidate_limit_ = 0;

  const auto left_s = [&] { return limited ? request.time_limit_s - elapsed_s() : 0.0; };
  const auto out_of_time = [&] { return limited && !(left_s() > 0.0); };
  // The local search on the ceil(K / 4) best tours (one at K <= 4), then ILS iterations on the best of those.
  const std::size_t searched = std::min(tours.size(), static_cast<std::size_t>((search_.width + 3) / 4));
  std::vector<int> best = tours.front().second;
  double best_return = tours.front().first;
  for (std::size_t k = 0; k < searched && !out_of_time(); ++k) {
    IlsResult local = polish_tour(p, tours[k].second, 0, left_s(), *rng_);
    out.time_limit_hit = out.time_limit_hit || local.time_limit_hit;
    if (local.discounted_return > best_return) {
      best_return = local.discounted_return;
      best = std::move(local.order);
    }
  }
  // ILS iterations that grow with the tour: ceil(m / 20), a fixed budget.
  const int iterations = search_.polish_iterations >= 0 ? search_.polish_iterations : (m + 19) / 20;
  if (!out_of_time() && iterations > 0) {
    IlsResult polished = polish_tour(p, best, iterations, left_s(), *rng_);
    out.time_limit_hit = out.time_limit_hit || polished.time_limit_hit;
    if (polished.discounted_return > best_return) {
      best_return = polished.discounted_return;
      best = std::move(polished.order);
    }
  } else if (out_of_time()) {
    out.time_limit_hit = true;
  }
  out.order = std::move(best);
  out.planned_return = best_return;
  last_plan_s_ = elapsed_s();
  return out;
}

}  // namespace uavsim
