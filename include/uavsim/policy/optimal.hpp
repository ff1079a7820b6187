#pragma once
// The exact optimum of the discounted return sum_k gamma^k R_k, by dynamic programming over (UAV location,
// set of waiting nodes) for the priorities of the nodes still waiting:
//
//   V(l, W) = max_{a in W} [ R(l, W, a) + gamma V(a, W \ {a}) ],   V(l, {}) = 0
//
// with R eq. 5 on the analytic leg. (n + 1) 2^n values: about 22 nodes at most (8 bytes a value plus 1
// byte of argmax; 20 nodes take 190 MB). It is the reference for optimality gaps. When a state's waiting
// priorities (or the nodes' data at its start) differ from those the table was built for (the dynamic
// system's rounds), it rebuilds the table.
//
// (location, set) has no time in it: with nodes that sense (service times that grow while they wait), the
// table is built with each node's service time as it would be at the plan's start, the exact optimum of
// that fixed-service problem (DecisionProblem::leg_at_plan_start), and solves_fixed_service_approximation()
// says so for the outputs.

#include <bit>
#include <vector>

#include "uavsim/policy/policy.hpp"

namespace uavsim {

/// The exact optimum by dynamic programming; registered as "optimal".
class OptimalPolicy final : public Policy {
 public:
  static constexpr int kMaxNodes = 22;  ///< largest problem it accepts: (n + 1) 2^n values

  /// Throws InputError if the problem has more than kMaxNodes nodes.
  OptimalPolicy(const DecisionProblem& problem, double gamma);

  int choose(const State& state) override;
  /// The optimal discounted return from `state` (rebuilding the table for its priorities if needed).
  double value(const State& state);
  /// Whether the problem's service times depend on time, so that the table is the optimum of the
  /// fixed-service problem at each plan's start rather than of the problem itself.
  bool solves_fixed_service_approximation() const { return !problem_.fixed_service(); }
  /// `solved`: "exact", or the fixed-service approximation when nodes sense.
  std::vector<std::pair<std::string, std::string>> info() const override;

 private:
  static std::uint64_t waiting_set(const State& state);
  /// Calls f(node) for every node in the set `waiting`, lowest index first.
  template <class F>
  static void for_each_in(std::uint64_t waiting, F&& f) {
    while (waiting != 0) {
      f(std::countr_zero(waiting));
      waiting &= waiting - 1;
    }
  }
  void prepare(const State& state);
  std::size_t index(std::uint64_t waiting, int location) const {
    return static_cast<std::size_t>(waiting) * (problem_.node_count() + 1) + location;
  }

  const DecisionProblem& problem_;
  double gamma_;
  std::vector<int> priorities_;      // the priorities the table is built for
  StartData start_bytes_;            // and the nodes' data at the start
  std::vector<double> value_;        // V(l, W) at index(W, l)
  std::vector<std::uint8_t> best_;   // the argmax
  bool built_ = false;
};

}  // namespace uavsim
