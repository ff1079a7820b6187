#pragma once
// Action selection shared by the policies.

#include "uavsim/common/rng.hpp"
#include "uavsim/model/decision_problem.hpp"

namespace uavsim {

/// A waiting node drawn uniformly.
inline int random_waiting_node(const State& state, Rng& rng) {
  std::uint32_t skip = rng.below(static_cast<std::uint32_t>(state.waiting_count));
  if (state.priority.size() <= kMaskedNodes) {
    assert(state.waiting_mask == waiting_mask_of(state.priority));  // checked in the sanitizers' builds
    std::uint64_t mask = state.waiting_mask;
    for (; skip > 0; --skip) mask &= mask - 1;  // drop the lowest waiting node, `skip` times
    return std::countr_zero(mask);
  }
  int node = 0;
  for (;; ++node) {
    if (state.priority[node] != 0 && skip-- == 0) return node;
  }
}

/// The lowest-indexed waiting node.
inline int first_waiting_node(const State& state) {
  if (state.priority.size() <= kMaskedNodes) {
    assert(state.waiting_mask == waiting_mask_of(state.priority));  // checked in the sanitizers' builds
    return std::countr_zero(state.waiting_mask);
  }
  int node = 0;
  while (state.priority[node] == 0) ++node;
  return node;
}

/// The waiting node with the largest value(node); ties go to the lowest index (and the first waiting node
/// stays the best unless a later one is strictly larger: so with NaN values too). -1 if no node waits. The
/// first waiting node is found before the loop, so that the loop does not test for "no best yet".
template <class Value>
inline int best_waiting_node_by(const State& state, Value&& value) {
  const std::uint8_t* priority = state.priority.data();
  const int n = static_cast<int>(state.priority.size());
  if (n <= kMaskedNodes) {
    assert(state.waiting_mask == waiting_mask_of(state.priority));  // checked in the sanitizers' builds
    std::uint64_t mask = state.waiting_mask;
    if (mask == 0) return -1;
    int best = std::countr_zero(mask);
    double best_value = value(best);
    for (mask &= mask - 1; mask != 0; mask &= mask - 1) {
      const int node = std::countr_zero(mask);
      const double v = value(node);
      if (v > best_value) {
        best = node;
        best_value = v;
      }
    }
    return best;
  }
  int node = 0;
  while (node < n && priority[node] == 0) ++node;
  if (node == n) return -1;
  int best = node;
  double best_value = value(node);
  for (++node; node < n; ++node) {
    if (priority[node] == 0) continue;
    const double v = value(node);
    if (v > best_value) {
      best = node;
      best_value = v;
    }
  }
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
