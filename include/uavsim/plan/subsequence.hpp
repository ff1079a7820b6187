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
//   gamma^k0 [ A(sigma) - S_after W(sigma) ]   (its own steps, except the leg into a_0)
//
// to J, with
//
//   A(sigma) = sum_{i=0}^{m-1} gamma^i w1 sp_{a_i}
//            - sum_{i=1}^{m-1} gamma^i [ w2 t(a_{i-1}, a_i) sum_{i' > i} sp_{a_i'} + w3 e(a_{i-1}, a_i) ],
//   W(sigma) = w2 B(sigma),   B(sigma) = sum_{i=1}^{m-1} gamma^i t(a_{i-1}, a_i)   (its discounted leg times),
//   P(sigma) = sum_i sp_{a_i},   Q(sigma) = P(sigma) - sp_{a_0}   (what waits once its first node is served).
//
// Concatenation, through the connecting leg c = (last(sigma1), first(sigma2)), with T_c = w2 t_c and
// E_c = w3 e_c:
//
//   m = m1 + m2,   P = P1 + P2,   Q = Q1 + P2,
//   A = A1 - P2 W1 + gamma^{m1} [ A2 - T_c Q2 - E_c ],
//   W = W1 + gamma^{m1} ( T_c + W2 ).
//
// The start is a rooted subsequence with m = 0, A = W = P = Q = 0 and the start as its last location; a
// subsequence that begins with it has its first leg inside, and the whole tour's J is
// A(start (+) v_0 (+) ... (+) v_{n-1}). A reversed piece of a tour is just another subsequence (its legs
// run the other way, which matters when t or e is asymmetric). W and the scaled legs T, E (w2 B rather
// than B) save three of the join's multiplications; inline, because every move evaluation is a few joins.

#include <cstddef>
#include <span>
#include <vector>

#include "uavsim/plan/tour_problem.hpp"

namespace uavsim {

/// The summary of a subsequence of a tour: enough to place it anywhere in O(1).
struct Subsequence {
  double a = 0.0;             ///< A: discounted revenue of its own steps from its first node, nothing after it
  double w = 0.0;             ///< W = w2 B: the waiting penalty per unit of priority mass after it
  double priority_sum = 0.0;  ///< P: sum of its nodes' sp
  double after_first = 0.0;   ///< Q: P less its first node's sp (P itself if it begins at the start)
  int length = 0;             ///< m: its nodes (the start is not one)
  int first = -1;             ///< its first node (local index; -1 if it begins at the start or is empty)
  int last = -1;              ///< the location it ends at (0: the start, i + 1: node i; -1 if empty)

  /// Whether it holds neither node nor start: the neutral element of the concatenation.
  bool empty() const { return last < 0; }
};

/// Builds and concatenates subsequences of one TourProblem. Holds its legs scaled by the weights
/// (w2 t, w3 e, interleaved), its priorities and gamma^k for k = 0..n.
class SubsequenceAlgebra {
 public:
  /// The algebra of `problem`, which must pass check_tour_problem (not checked here).
  explicit SubsequenceAlgebra(const TourProblem& problem) : n_(problem.node_count), w1_(problem.weights.w1) {
    priority_.assign(problem.priority.begin(), problem.priority.end());
    legs_.resize(problem.time_s.size());
    for (std::size_t i = 0; i < legs_.size(); ++i) {
      legs_[i] = {problem.weights.w2 * problem.time_s[i], problem.weights.w3 * problem.energy_j[i]};
    }
    gamma_power_.resize(static_cast<std::size_t>(n_) + 1);
    double power = 1.0;
    for (double& p : gamma_power_) {
      p = power;
      power *= problem.gamma;
    }
  }

  int node_count() const { return n_; }                        ///< n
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
    s.priority_sum = priority_[node];
    s.a = w1_ * s.priority_sum;
    s.length = 1;
    s.first = node;
    s.last = node + 1;
    return s;
  }

  /// sigma1 (+) sigma2: sigma1's nodes, then the leg to sigma2's first node, then sigma2's. Either may be
  /// empty; sigma2 must not begin at the start.
  Subsequence join(const Subsequence& s1, const Subsequence& s2) const {
    if (s2.empty()) return s1;
    if (s1.empty()) return s2;
    return concat(s1, s2);
  }

  /// join for two non-empty subsequences (sigma1 may be the start alone): the move scans' inner step.
  Subsequence concat(const Subsequence& s1, const Subsequence& s2) const {
    const Leg& c = leg(s1.last, s2.first);
    const double g = gamma_power_[s1.length];
    Subsequence s;
    s.a = s1.a - s2.priority_sum * s1.w + g * (s2.a - c.waiting * s2.after_first - c.energy);
    s.w = s1.w + g * (c.waiting + s2.w);
    s.priority_sum = s1.priority_sum + s2.priority_sum;
    s.after_first = s1.after_first + s2.priority_sum;
    s.length = s1.length + s2.length;
    s.first = s1.first;
    s.last = s2.last;
    return s;
  }

  /// A(sigma1 (+) sigma2) alone: the return of a whole tour, when sigma1 begins at the start and sigma2
  /// ends the tour. sigma1 must not be empty; sigma2 may be. Cheaper than join.
  double joined_a(const Subsequence& s1, const Subsequence& s2) const {
    if (s2.empty()) return s1.a;
    const Leg& c = leg(s1.last, s2.first);
    return s1.a - s2.priority_sum * s1.w + gamma_power_[s1.length] * (s2.a - c.waiting * s2.after_first - c.energy);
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
    double waiting;  // w2 t
    double energy;   // w3 e
  };
  const Leg& leg(int from, int to) const { return legs_[static_cast<std::size_t>(from) * n_ + to]; }

  int n_;
  double w1_;
  std::vector<double> priority_;
  std::vector<Leg> legs_;
  std::vector<double> gamma_power_;
};

}  // namespace uavsim
