#pragma once
// Action selection shared by the policies.

#include "uavsim/common/rng.hpp"
#include "uavsim/model/decision_problem.hpp"

namespace uavsim {

/// A waiting node drawn uniformly.
inline int random_waiting_node(const State& state, Rng& rng) {
  std::uint32_t skip = rng.below(static_cast<std::uint32_t>(state.waiting_count));
  int node = 0;
  for (;; ++node) {
    if (state.priority[node] != 0 && skip-- == 0) return node;
  }
}

/// The lowest-indexed waiting node.
inline int first_waiting_node(const State& state) {
  int node = 0;
  while (state.priority[node] == 0) ++node;
  return node;
}

/// The waiting node with the largest value(node); ties go to the lowest index.
template <class Value>
inline int best_waiting_node_by(const State& state, Value&& value) {
  int best = -1;
  double best_value = 0.0;
  for_each_waiting(state, [&](int node) {
    const double v = value(node);
    if (best < 0 || v > best_value) {
      best = node;
      best_value = v;
    }
  });
  return best;
}

/// argmax over the waiting nodes of a table row (nullptr: a row never stored, all zeros).
inline int best_waiting_node(const State& state, const double* row) {
  if (row == nullptr) return first_waiting_node(state);
  return best_waiting_node_by(state, [row](int node) { return row[node]; });
}

/// Epsilon-greedy: with probability epsilon a uniform waiting node, else greedy().
template <class Greedy>
inline int epsilon_greedy(const State& state, double epsilon, Rng& rng, Greedy&& greedy) {
  if (epsilon > 0.0 && rng.uniform01() < epsilon) return random_waiting_node(state, rng);
  return greedy();
}

}  // namespace uavsim
