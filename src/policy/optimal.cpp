#include "uavsim/policy/optimal.hpp"

#include "uavsim/common/errors.hpp"
#include "uavsim/policy/registry.hpp"

namespace uavsim {

OptimalPolicy::OptimalPolicy(const DecisionProblem& problem, double gamma) : problem_(problem), gamma_(gamma) {
  if (problem.node_count() > kMaxNodes) {
    throw InputError("optimal takes at most " + std::to_string(kMaxNodes) + " nodes (its table has (n + 1) 2^n entries); the scenario has " +
                     std::to_string(problem.node_count()));
  }
}

void OptimalPolicy::prepare(const State& state) {
  const int n = problem_.node_count();
  bool same = built_;
  for_each_node(state.waiting_mask, [&](int node) { same = same && priorities_[node] == state.priority[node]; });
  if (same) return;

  // Priorities of the waiting nodes from the state; a node already served keeps what it had, or 1 (it
  // never matters from here on, but every entry of the table must be defined).
  priorities_.resize(n, 1);
  for_each_node(state.waiting_mask, [&](int node) { priorities_[node] = state.priority[node]; });

  const std::uint64_t subsets = std::uint64_t{1} << n;
  value_.assign(subsets * (n + 1), 0.0);
  best_.assign(subsets * (n + 1), 0);
  // W \ {a} < W as integers, so increasing W sees every successor first.
  for (std::uint64_t waiting = 1; waiting < subsets; ++waiting) {
    int priority_sum = 0;
    for_each_node(waiting, [&](int node) { priority_sum += priorities_[node]; });
    for (int location = 0; location <= n; ++location) {
      // Reachable: the start (with any set waiting: rounds may begin with nodes gone), or a served node.
      if (location > 0 && ((waiting >> (location - 1)) & 1u)) continue;
      double best_value = 0.0;
      int best_node = -1;
      for_each_node(waiting, [&](int node) {
        const Leg& l = problem_.leg(location, node);
        const int sp = priorities_[node];
        const double r = revenue(problem_.weights(), sp, priority_sum - sp, l.duration_s(), l.energy_j);
        const double v = r + gamma_ * value_[index(waiting & ~(std::uint64_t{1} << node), node + 1)];
        if (best_node < 0 || v > best_value) {
          best_value = v;
          best_node = node;
        }
      });
      value_[index(waiting, location)] = best_value;
      best_[index(waiting, location)] = static_cast<std::uint8_t>(best_node);
    }
  }
  built_ = true;
}

int OptimalPolicy::choose(const State& state) {
  prepare(state);
  return best_[index(state.waiting_mask, state.location)];
}

double OptimalPolicy::value(const State& state) {
  prepare(state);
  return value_[index(state.waiting_mask, state.location)];
}

namespace {
const PolicyRegistrar kOptimal{
    {"optimal", "exact optimum of the discounted return by dynamic programming (up to 22 nodes)", {},
     [](const PolicyContext& c) { return std::make_unique<OptimalPolicy>(c.problem, c.learning.gamma); }}};
}  // namespace

}  // namespace uavsim
