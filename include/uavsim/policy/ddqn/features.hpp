#pragma once
// What the ddqn network sees of a state: one row of features per waiting node, and a few features of the
// whole state. The same function serves training and serving, so a trained network meets at run time the
// numbers it learned from. Every feature is scale-free (lengths over the layout's own length scale, rewards
// over the state's reward scale), so one network serves layouts of any size and density.
//
// Scales, from the problem (n nodes, the bounding box of the nodes and the start of area A):
//
//   L = sqrt(A / n)       the spacing of the nodes (122 m at the paper's density of 6 cells of 50 m a node)
//   S = sqrt(A)           the field's side
//   T = L / V             the flight over one spacing
//   c(s) = |w2| P(s) T + |w3| P(V) T + 4 |w1|    the reward scale of state s, P(s) the waiting priority sum
//
// The network learns Q(s, a) / c(s): dividing every action's value by the same positive c(s) leaves the
// argmax alone, and keeps the targets of order 1 from the first step of a 200-node tour to its last
// (the Bellman target becomes r / c(s) + gamma (c(s') / c(s)) Q~(s', a*), see ddqn_policy.hpp).
//
// Node features (waiting node i, the UAV at u, the waiting set W):
//   0  d(u, i) / L                          how far
//   1  sp_i / 4                             its priority
//   2  R(s, i) / c(s)                       eq. 5 of the step to it, with its service time on arrival
//   3  hover_i / T                          its service time on arrival
//   4  (x_i - x_u) / d(u, i),  5  (y_i - y_u) / d(u, i)   its direction from the UAV (0 at the UAV)
//   6  d(i, g) / S                          from g, the priority-weighted centre of W
//   7  min_{j in W, j != i} d(i, j) / L     its nearest waiting neighbour (among its k nearest; 4 if none)
//   8  sum_{j in K_i cap W} sp_j exp(-d(i, j) / (L / 2)) / 4     the waiting priority close to it
//   9  sum_{j in K_i cap W} sp_j exp(-d(i, j) / L) / 4           ... and around it (K_i: its k nearest)
//  10  1 if i is the waiting node nearest the UAV (greedy's choice), else 0
//  11  min(d(u, i) / d(u, nearest) - 1, 10)
// State features:
//   0  |W| / n,  1  P(s) / (4 |W|),  2  min(|W|, K) / K,  3  d(u, g) / S,  4  min(d(u, g) / L, K) / K,
//   5  the waiting priority-4 nodes' share of |W|
// with K = 3 / (1 - gamma) (60 at the paper's gamma): the steps that matter to a discounted return. Every
// feature saturates or is a ratio, so that a state of a 1000-node layout looks like one of a 200-node
// layout wherever the two differ beyond the discount's horizon.
//
// Views. The decision problem is the same after any rotation or reflection of the plane (distances, and so
// every duration, energy and revenue, are unchanged), so its exact Q-values are too. Of the features, only
// the direction (4, 5) changes under the eight that keep an axis-aligned box axis-aligned (the symmetries
// of the square: x and y swapped and either negated), and it changes by the same signed permutation:
// view v of a state is its features with (4, 5) transformed by
//   v & 1: swap x and y,   v & 2: negate x,   v & 4: negate y        (v = 0 .. 7; view 0 is the state)
// which are exactly the features of the state of the layout so transformed (tested:
// DdqnFeatures.AViewIsTheFeaturesOfTheRotatedOrReflectedLayout).
// A network is not exactly invariant; averaging its Q-values over the views makes it so (DdqnPolicy).

#include <cstdint>
#include <vector>

#include "uavsim/model/decision_problem.hpp"

namespace uavsim {

/// The features of the states of one decision problem: its scales and each node's nearest neighbours,
/// computed once, then the features of any state of it. Immutable; shared by the states of the problem.
class DdqnFeatures {
 public:
  static constexpr int kNodeFeatures = 12;   ///< per waiting node
  static constexpr int kStateFeatures = 6;   ///< per state
  static constexpr int kNeighbours = 16;     ///< k nearest nodes kept per node
  /// The version of this feature layout: a model file records it, and loading refuses another.
  static constexpr int kVersion = 2;
  /// The views of a state: the eight symmetries of the square, applied to the direction features.
  static constexpr int kViews = 8;

  /// Transforms `node_features` (rows of kNodeFeatures, from compute()) into view `view` (0 .. kViews - 1)
  /// of the same state, in place: view 0 leaves them alone.
  static void to_view(int view, std::vector<float>& node_features);

  /// The features of `problem`'s states under discount `gamma` (the problem must outlive this object).
  explicit DdqnFeatures(const DecisionProblem& problem, double gamma = 0.95);

  /// Writes state `state`'s features: `nodes` the waiting nodes in index order, `node_features` one row
  /// of kNodeFeatures floats per waiting node (row-major), `state_features` kStateFeatures floats, and
  /// returns c(s), the state's reward scale. The vectors are resized (no allocation once large enough).
  double compute(const State& state, std::vector<int>& nodes, std::vector<float>& node_features,
                 std::vector<float>& state_features) const;

  /// c(s): the reward scale of state `state` (computed by compute() too).
  double reward_scale(const State& state) const;

  const DecisionProblem& problem() const { return problem_; }  ///< the problem's
  double spacing_m() const { return spacing_m_; }  ///< L
  double side_m() const { return side_m_; }        ///< S

 private:
  const DecisionProblem& problem_;
  double spacing_m_;  // L
  double side_m_;     // S
  double time_scale_s_;  // T
  double horizon_;       // K = 3 / (1 - gamma)
  int neighbours_;    // k: min(kNeighbours, n - 1)
  std::vector<int> neighbour_;         // n x k: node i's k nearest other nodes, nearest first
  std::vector<double> neighbour_m_;    // n x k: their distances
  std::vector<double> close_weight_;   // n x k: exp(-d / (L / 2)), of the same neighbours
  std::vector<double> around_weight_;  // n x k: exp(-d / L)
};

}  // namespace uavsim
