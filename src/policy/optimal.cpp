#include "uavsim/policy/optimal.hpp"

#include <limits>

#include "uavsim/common/errors.hpp"
#include "uavsim/common/text.hpp"
#include "uavsim/policy/registry.hpp"
#include "uavsim/common/stop_request.hpp"

namespace uavsim {

OptimalPolicy::OptimalPolicy(const DecisionProblem& problem, double gamma) : problem_(problem), gamma_(gamma) {
  if (problem.node_count() > kMaxNodes) {
    throw InputError("optimal takes at most " + std::to_string(kMaxNodes) + " nodes (its table has (n + 1) 2^n entries); the scenario has " +
                     std::to_string(problem.node_count()));
  }
}

std::uint64_t OptimalPolicy::waiting_set(const State& state) {
  std::uint64_t waiting = 0;
  for_each_waiting(state, [&](int node) { waiting |= std::uint64_t{1} << node; });
  return waiting;
}

void OptimalPolicy::prepare(const State& state) {
  const int n = problem_.node_count();
  bool same = built_ && state.start_bytes == start_bytes_;
  for_each_waiting(state, [&](int node) { same = same && priorities_[node] == state.priority[node]; });
  if (same) return;

  // Priorities of the waiting nodes from the state; a node already served keeps what it had, or 1 (it
  // never matters from here on, but every entry of the table must be defined).
  priorities_.resize(n, 1);
  for_each_waiting(state, [&](int node) { priorities_[node] = state.priority[node]; });
  start_bytes_ = state.start_bytes;
  // The legs, with each node's service time as at this plan's start: (location, set) has no time in it.
  std::vector<Leg> legs(static_cast<std::size_t>(n + 1) * n);
  for (int from = 0; from <= n; ++from) {
    for (int to = 0; to < n; ++to) legs[static_cast<std::size_t>(from) * n + to] = problem_.leg_at_plan_start(state, from, to);
  }

  const std::uint64_t subsets = std::uint64_t{1} << n;
  value_.assign(subsets * (n + 1), 0.0);
  best_.assign(subsets * (n + 1), 0);
  // W \ {a} < W as integers, so increasing W sees every successor first.
  for (std::uint64_t waiting = 1; waiting < subsets; ++waiting) {
    // A stop request (SIGINT) ends the programme, which at 22 nodes takes minutes: no plan (choose() then
    // serves any waiting node, and the episode loop stops before the next decision).
    if ((waiting & 0xfff) == 0 && stop_requested()) {
      built_ = false;
      value_.clear();
      return;
    }
    int priority_sum = 0;
    for_each_in(waiting, [&](int node) { priority_sum += priorities_[node]; });
    for (int location = 0; location <= n; ++location) {
      // Reachable: the start (with any set waiting: rounds may begin with nodes gone), or a served node.
      if (location > 0 && ((waiting >> (location - 1)) & 1u)) continue;
      double best_value = 0.0;
      int best_node = -1;
      for_each_in(waiting, [&](int node) {
        const Leg& l = legs[static_cast<std::size_t>(location) * n + node];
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
  if (!built_) {  // stopped while it was built: any waiting node (the episode ends before the next decision)
    int first = -1;
    for_each_waiting(state, [&](int node) { first = first < 0 ? node : first; });
    return first;
  }
  return best_[index(waiting_set(state), state.location)];
}

double OptimalPolicy::value(const State& state) {
  prepare(state);
  if (!built_) return std::numeric_limits<double>::quiet_NaN();
  return value_[index(waiting_set(state), state.location)];
}

std::vector<std::pair<std::string, std::string>> OptimalPolicy::info() const {
  if (!solves_fixed_service_approximation()) return {{"solved", "exact optimum of the discounted return"}};
  return {{"solved",
           "optimum of the fixed-service problem: nodes sense, so service times grow with time, which the DP's "
           "(location, set) state cannot hold; each plan uses every node's service time at the plan's start"}};
}

namespace {
const PolicyRegistrar kOptimal{
    {"optimal", "exact optimum of the discounted return by dynamic programming (up to 22 nodes)", {},
     [](const PolicyContext& c) {
       if (c.problem.shares_medium()) {
         throw SettingError("radio.range_m", shortest_text(c.problem.range_m()),
                            "optimal's dynamic programme does not model the shared medium (uploads in range); set it "
                            "to 0 or use another policy");
       }
       return std::make_unique<OptimalPolicy>(c.problem, c.learning.gamma);
     }}};
}  // namespace

}  // namespace uavsim
