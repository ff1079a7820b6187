#pragma once
// Tour problems for the planner's tests and its benchmark (bench/plan_bench.cpp includes this file too, so
// that both measure on the same layouts).

#include <bit>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include "uavsim/common/rng.hpp"
#include "uavsim/plan/tour_problem.hpp"

namespace uavsim::test {

/// P(V) at V = 5 m/s with uavsim's rotor (docs/model.md), W.
inline constexpr double kFlightPower5MpsW = 215.836;

/// A layout like uavsim's: n nodes on distinct cell centres of a square grid of 50 m cells with
/// ceil(sqrt(6 n)) cells a side, the start at (0, 0), priorities uniform in 1..4, t = distance / 5 m/s (no
/// hover), e = P(5 m/s) t, default weights, gamma 0.95.
inline TourProblem grid_layout_problem(Rng& rng, int n) {
  const int side = static_cast<int>(std::ceil(std::sqrt(6.0 * n)));
  std::vector<int> cells(static_cast<std::size_t>(side) * side);
  std::iota(cells.begin(), cells.end(), 0);
  std::vector<double> x(static_cast<std::size_t>(n) + 1, 0.0);
  std::vector<double> y(static_cast<std::size_t>(n) + 1, 0.0);  // [0]: the start
  TourProblem problem;
  problem.node_count = n;
  for (int i = 0; i < n; ++i) {
    // A partial Fisher-Yates shuffle: distinct cells.
    const auto pick = i + rng.below(static_cast<std::uint32_t>(cells.size() - i));
    std::swap(cells[i], cells[pick]);
    x[i + 1] = 50.0 * (cells[i] % side) + 25.0;
    y[i + 1] = 50.0 * (cells[i] / side) + 25.0;
    problem.priority.push_back(1 + static_cast<int>(rng.below(4)));
  }
  for (int from = 0; from <= n; ++from) {
    for (int to = 0; to < n; ++to) {
      const double t = std::hypot(x[from] - x[to + 1], y[from] - y[to + 1]) / 5.0;
      problem.time_s.push_back(t);
      problem.energy_j.push_back(kFlightPower5MpsW * t);
    }
  }
  return problem;
}

/// n nodes with asymmetric random legs: t uniform in [1, 100) s, e uniform in [0, 5000) J, priorities
/// uniform in 1..4.
inline TourProblem random_matrix_problem(Rng& rng, int n, RevenueWeights weights = {}, double gamma = 0.95) {
  TourProblem problem;
  problem.node_count = n;
  problem.weights = weights;
  problem.gamma = gamma;
  for (int i = 0; i < n; ++i) problem.priority.push_back(1 + static_cast<int>(rng.below(4)));
  for (int k = 0; k < (n + 1) * n; ++k) {
    problem.time_s.push_back(1.0 + 99.0 * rng.uniform01());
    problem.energy_j.push_back(5000.0 * rng.uniform01());
  }
  return problem;
}

/// A uniformly random permutation of 0..n-1.
inline std::vector<int> random_order(Rng& rng, int n) {
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  for (int i = n - 1; i > 0; --i) std::swap(order[i], order[rng.below(static_cast<std::uint32_t>(i + 1))]);
  return order;
}

/// The exact optimum of J, by dynamic programming over (location, waiting set W), written from the
/// objective and nothing else of the planner:
///   V(l, W) = max_{a in W} [ R(l, a, W) + gamma V(a, W \ a) ],   V(l, {}) = 0,
///   R(l, a, W) = w1 sp_a - w2 t(l, a) sum_{j in W \ a} sp_j - w3 e(l, a).
/// V(l, W) is kept for the nodes l outside W only (the start appears with the full set alone): n 2^n
/// doubles (168 MB at n = 20), O(n^2 2^n) time.
inline double exact_optimum(const TourProblem& p) {
  const int n = p.node_count;
  if (n == 0) return 0.0;
  const std::uint32_t full = (std::uint32_t{1} << n) - 1;
  std::vector<double> value((static_cast<std::size_t>(full) + 1) * n, 0.0);
  const auto best_from = [&](int location, std::uint32_t waiting) {
    int waiting_sum = 0;
    for (std::uint32_t rest = waiting; rest != 0; rest &= rest - 1) waiting_sum += p.priority[std::countr_zero(rest)];
    double best = -INFINITY;
    for (std::uint32_t rest = waiting; rest != 0; rest &= rest - 1) {
      const int a = std::countr_zero(rest);
      const std::size_t leg = static_cast<std::size_t>(location) * n + a;
      const double r = p.weights.w1 * p.priority[a] - p.weights.w2 * p.time_s[leg] * (waiting_sum - p.priority[a]) -
                       p.weights.w3 * p.energy_j[leg];
      const std::uint32_t after = waiting & ~(std::uint32_t{1} << a);
      const double v = r + p.gamma * (after == 0 ? 0.0 : value[static_cast<std::size_t>(after) * n + a]);
      if (v > best) best = v;
    }
    return best;
  };
  // W \ {a} < W as integers: increasing W sees every successor first.
  for (std::uint32_t waiting = 1; waiting < full; ++waiting) {
    for (int l = 0; l < n; ++l) {
      if ((waiting >> l) & 1u) continue;
      value[static_cast<std::size_t>(waiting) * n + l] = best_from(l + 1, waiting);
    }
  }
  return best_from(0, full);
}

}  // namespace uavsim::test
