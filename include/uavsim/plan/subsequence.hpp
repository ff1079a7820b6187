#pragma once
// O(1) evaluation of a tour's discounted return by concatenating subsequences, in the manner of GILS-RVND
// (Silva, Subramanian, Vidal, Ochi, EJOR 221, 2012) for the minimum latency problem, here for eq. 5 with
// a discount (uavsim/plan/tour_problem.hpp):
//
//   J(pi) = sum_k gamma^k R_k,   R_k = w1 sp_{v_k} - w2 t(u_k, v_k) S_{k+1} - w3 e(u_k, v_k).
//
// A subsequence sigma = (a_0, ..., a_{m-1}) of consecutive nodes of a tour, placed so that its first node is
// served at step k0 and a priority mass S_after still waits once its last node is served, adds
//
//   gamma^k0 [ A(sigma) - w2 S_after B(sigma) ]   (its own steps, except the leg into a_0)
//
// to J, with
//
//   A(sigma) = sum_{i=0}^{m-1} gamma^i w1 sp_{a_i}
//            - sum_{i=1}^{m-1} gamma^i [ w2 t(a_{i-1}, a_i) sum_{i' > i} sp_{a_i'} + w3 e(a_{i-1}, a_i) ],
//   B(sigma) = sum_{i=1}^{m-1} gamma^i t(a_{i-1}, a_i),      P(sigma) = sum_i sp_{a_i}.
//
// Concatenation, through the connecting leg c = (last(sigma1), first(sigma2)) with time t_c, energy e_c:
//
//   m = m1 + m2,   P = P1 + P2,
//   A = A1 - w2 P2 B1 + gamma^{m1} [ A2 - w2 t_c (P2 - sp_{first(sigma2)}) - w3 e_c ],
//   B = B1 + gamma^{m1} ( t_c + B2 ).
//
// The start is a rooted subsequence with m = 0, A = B = P = 0 and the start as its last location; a
// subsequence that begins with it has its first leg inside, and the whole tour's J is
// A(start (+) v_0 (+) ... (+) v_{n-1}). A reversed piece of a tour is just another subsequence (its legs
// run the other way, which matters when t or e is asymmetric). Inline: every move evaluation is a few joins.

#include <cstddef>
#include <span>
#include <vector>

#include "uavsim/plan/tour_problem.hpp"

namespace uavsim {

/// The summary of a subsequence of a tour: enough to place it anywhere in O(1).
struct Subsequence {
  double a = 0.0;               ///< A: discounted revenue of its own steps from its first node, nothing after it
  double b = 0.0;               ///< B: discounted sum of its internal leg times, s
  double priority_sum = 0.0;    ///< P: sum of its nodes' sp
  double first_priority = 0.0;  ///< sp of its first node (0 if it begins at the start or is empty)
  int length = 0;               ///< m: its nodes (the start is not one)
  int first = -1;               ///< its first node (local index; -1 if it begins at the start or is empty)
  int last = -1;                ///< the location it ends at (0: the start, i + 1: node i; -1 if empty)

  /// Whether it holds neither node nor start: the neutral element of the concatenation.
  bool empty() const { return last < 0; }
};

/// Builds and concatenates subsequences of one TourProblem. Holds a copy of its legs, interleaved, and
/// gamma^k for k = 0..n.
class SubsequenceAlgebra {
 public:
  /// The algebra of `problem`, which must pass check_tour_problem (not checked here).
  explicit SubsequenceAlgebra(const TourProblem& problem)
      : n_(problem.node_count), w1_(problem.weights.w1), w2_(problem.weights.w2), w3_(problem.weights.w3) {
    priority_.assign(problem.priority.begin(), problem.priority.end());
    legs_.resize(problem.time_s.size());
    for (std::size_t i = 0; i < legs_.size(); ++i) legs_[i] = {problem.time_s[i], problem.energy_j[i]};
    gamma_power_.resize(static_cast<std::size_t>(n_) + 1);
    double power = 1.0;
    for (double& p : gamma_power_) {
      p = power;
      power *= problem.gamma;
    }
  }

  int node_count() const { return n_; }  ///< n
  double gamma_power(int k) const { return gamma_power_[k]; }  ///< gamma^k, k in 0..n

  /// The start alone: where every tour begins.
  static Subsequence start() {
    Subsequence s;
    s.last = 0;
    return s;
  }

  /// Node `node` alone.
  Subsequence single(int node) const {
    Subsequence s;
    s.priority_sum = s.first_priority = priority_[node];
    s.a = w1_ * s.priority_sum;
    s.length = 1;
    s.first = node;
    s.last = node + 1;
    return s;
  }

  /// sigma1 (+) sigma2: sigma1's nodes, then the leg to sigma2's first node, then sigma2's. Either may be
  /// empty; sigma2 must not begin at the start.
  Subsequence join(const Subsequence& s1, const Subsequence& s2) const {
    if (s2.empty()) [[unlikely]] return s1;
    if (s1.empty()) [[unlikely]] return s2;
    const Leg& c = leg(s1.last, s2.first);
    const double g = gamma_power_[s1.length];
    Subsequence s;
    s.a = s1.a - w2_ * s2.priority_sum * s1.b +
          g * (s2.a - w2_ * c.time_s * (s2.priority_sum - s2.first_priority) - w3_ * c.energy_j);
    s.b = s1.b + g * (c.time_s + s2.b);
    s.priority_sum = s1.priority_sum + s2.priority_sum;
    s.first_priority = s1.first_priority;
    s.length = s1.length + s2.length;
    s.first = s1.first;
    s.last = s2.last;
    return s;
  }

  /// A(sigma1 (+) sigma2) alone: the return of a whole tour, when sigma1 begins at the start and sigma2
  /// ends the tour. Same preconditions as join; cheaper.
  double joined_a(const Subsequence& s1, const Subsequence& s2) const {
    if (s2.empty()) [[unlikely]] return s1.a;
    if (s1.empty()) [[unlikely]] return s2.a;
    const Leg& c = leg(s1.last, s2.first);
    return s1.a - w2_ * s2.priority_sum * s1.b +
           gamma_power_[s1.length] * (s2.a - w2_ * c.time_s * (s2.priority_sum - s2.first_priority) - w3_ * c.energy_j);
  }

  /// The subsequence `nodes`, in that order (empty if `nodes` is).
  Subsequence of(std::span<const int> nodes) const {
    Subsequence s;
    for (const int node : nodes) s = join(s, single(node));
    return s;
  }

  /// The subsequence `nodes`, last to first (for the reversed pieces of 2-opt).
  Subsequence reversed(std::span<const int> nodes) const {
    Subsequence s;
    for (const int node : nodes) s = join(single(node), s);
    return s;
  }

  /// The start followed by `nodes`: with a whole tour, its A is J.
  Subsequence rooted(std::span<const int> nodes) const { return join(start(), of(nodes)); }

 private:
  struct Leg {
    double time_s;
    double energy_j;
  };
  const Leg& leg(int from, int to) const { return legs_[static_cast<std::size_t>(from) * n_ + to]; }

  int n_;
  double w1_;
  double w2_;
  double w3_;
  std::vector<double> priority_;
  std::vector<Leg> legs_;
  std::vector<double> gamma_power_;
};

}  // namespace uavsim
