#pragma once
// What a tour planner optimises: the order in which a UAV at a start location serves n waiting nodes, each
// once, judged by the discounted return of the paper's eq. 5 (uavsim/model/revenue.hpp),
//
//   J(pi) = sum_{k=0}^{n-1} gamma^k R_k,
//   R_k   = w1 sp_{v_k} - w2 t(u_k, v_k) S_{k+1} - w3 e(u_k, v_k),   S_{k+1} = sum_{j > k} sp_{v_j},
//
// for pi = (v_0, ..., v_{n-1}), u_0 the start and u_k = v_{k-1}: the waiting penalty of step k runs over
// the nodes still waiting once v_k is served. With w2 > 0 this is a weighted, discounted minimum-latency
// problem with an energy term. A TourProblem has node indices 0..n-1 of its own: the caller maps the nodes
// still waiting (a subset of the real ones) into it, and the start is wherever the UAV is.

#include <span>
#include <vector>

#include "uavsim/model/revenue.hpp"

namespace uavsim {

/// One planning problem: the waiting nodes (local indices 0..n-1), their priorities and every leg's time
/// and energy. Rows of the matrices are where a leg starts (0: the start, i + 1: node i), columns the node
/// it ends at, so that element [from * n + to] is the leg from location `from` to node `to`.
struct TourProblem {
  int node_count = 0;            ///< n, the nodes to serve (0: nothing to plan)
  std::vector<int> priority;     ///< sp of each node, 1..4; n entries
  std::vector<double> time_s;    ///< t(from, to): flight plus hover, s; (n + 1) x n, row-major
  std::vector<double> energy_j;  ///< e(from, to): what the UAV spends over that time, J; (n + 1) x n
  RevenueWeights weights;        ///< w1, w2, w3 of eq. 5; any finite reals
  double gamma = 0.95;           ///< the discount factor, in [0, 1]

  /// t of the leg from location `from` (0: start, i + 1: node i) to node `to`.
  double leg_time_s(int from, int to) const { return time_s[static_cast<std::size_t>(from) * node_count + to]; }
  /// e of the leg from location `from` (0: start, i + 1: node i) to node `to`.
  double leg_energy_j(int from, int to) const { return energy_j[static_cast<std::size_t>(from) * node_count + to]; }
};

/// Checks `problem` in full: n >= 0, the sizes of the vectors, priorities 1..4, finite times, energies
/// and weights, gamma in [0, 1]. Throws std::invalid_argument naming the field, the value and the range.
/// O(n^2).
void check_tour_problem(const TourProblem& problem);

/// Throws std::invalid_argument unless `order` holds each of 0..n-1 exactly once (n = problem.node_count).
void check_tour_order(const TourProblem& problem, std::span<const int> order);

/// J(order) by direct summation of eq. 5, step by step: the reference every faster evaluation is tested
/// against. `order` must be a permutation of 0..n-1 (checked, as are the sizes of the problem's vectors,
/// but not their values: check_tour_problem does that). O(n).
double tour_return(const TourProblem& problem, std::span<const int> order);

}  // namespace uavsim
