#pragma once
// Baseline: the floor of an engine-free trainer. Double Q-learning (van Hasselt 2010, uavsim's default
// selector: a fair coin per update, epsilon-greedy on Q_A + Q_B) under the paper's schedule, written as one
// dense, allocation-free loop with nothing but the algorithm in it: no World, no Policy interface, no
// per-episode records. It draws from the same generator in the same order as uavsim's double-q, so it
// learns the same tables and the same tour: the benchmark checks that, so the two time the same work.
//
// This is a yardstick for bench/, not part of uavsim.

#include <bit>
#include <cstdint>
#include <vector>

#include "uavsim/common/rng.hpp"
#include "uavsim/model/decision_problem.hpp"
#include "uavsim/run/epsilon_schedule.hpp"

namespace uavsim::bench {

class DenseDoubleQ {
 public:
  DenseDoubleQ(const DecisionProblem& problem, double alpha, double gamma)
      : n_(problem.node_count()), alpha_(alpha), gamma_(gamma), weights_(problem.weights()),
        initial_(problem.initial_state()) {
    const std::uint64_t keys = problem.state_count();
    q_a_.assign(keys * n_, 0.0);
    q_b_.assign(keys * n_, 0.0);
    for (int from = 0; from <= n_; ++from) {
      for (int to = 0; to < n_; ++to) {
        const Leg leg = problem.leg_at_plan_start(initial_, from, to);
        duration_s_.push_back(leg.duration_s());
        energy_j_.push_back(leg.energy_j);
      }
    }
    stride_ = keys / (n_ + 1);
    for (int i = 0; i < n_; ++i) initial_mask_ |= std::uint64_t{1} << i;
    std::uint64_t power = 1;
    for (int i = 0; i < n_; ++i, power *= 5) power_of_5_.push_back(power);
  }

  void clear() {
    std::fill(q_a_.begin(), q_a_.end(), 0.0);
    std::fill(q_b_.begin(), q_b_.end(), 0.0);
  }

  /// Trains `episodes` episodes; returns the sum of every episode's revenue (so that nothing is dead code).
  double train(int episodes, const EpsilonSchedule& schedule, Rng& rng) {
    double total = 0.0;
    for (int episode = 1; episode <= episodes; ++episode) {
      const double epsilon = schedule.at(episode);
      int location = 0;
      std::uint64_t mask = initial_mask_;
      std::uint64_t key = initial_.key;
      int priority_sum = initial_.priority_sum;
      std::uint8_t priority[kMaxKeyedNodes];
      for (int i = 0; i < n_; ++i) priority[i] = initial_.priority[i];
      while (mask != 0) {
        // Epsilon-greedy on Q_A + Q_B; ties to the lowest index.
        int node;
        if (epsilon > 0.0 && rng.uniform01() < epsilon) {
          std::uint64_t m = mask;
          for (std::uint32_t skip = rng.below(static_cast<std::uint32_t>(std::popcount(m))); skip > 0; --skip) m &= m - 1;
          node = std::countr_zero(m);
        } else {
          node = argmax_sum(key, mask);
        }
        // The step: eq. 5 on the analytic leg.
        const int leg = location * n_ + node;
        const int sp = priority[node];
        const double revenue =
            weights_.w1 * sp - weights_.w2 * (priority_sum - sp) * duration_s_[leg] - weights_.w3 * energy_j_[leg];
        const std::uint64_t next_mask = mask & ~(std::uint64_t{1} << node);
        const std::uint64_t next_key =
            key + static_cast<std::uint64_t>(node + 1 - location) * stride_ - sp * power_of_5_[node];
        // The update of one table, chosen by a fair coin, bootstrapping on the other at its own argmax.
        const bool update_a = rng.coin();
        double* updated = update_a ? q_a_.data() : q_b_.data();
        const double* other = update_a ? q_b_.data() : q_a_.data();
        double target = revenue;
        if (next_mask != 0) target += gamma_ * other[next_key * n_ + argmax(updated + next_key * n_, next_mask)];
        double& q = updated[key * n_ + node];
        q += alpha_ * (target - q);

        total += revenue;
        priority[node] = 0;
        priority_sum -= sp;
        mask = next_mask;
        key = next_key;
        location = node + 1;
      }
    }
    return total;
  }

  /// The greedy tour (exploration off), 0-based nodes.
  std::vector<int> greedy_order() const {
    std::vector<int> order;
    std::uint64_t mask = initial_mask_;
    std::uint64_t key = initial_.key;
    int location = 0;
    while (mask != 0) {
      const int node = argmax_sum(key, mask);
      key = key + static_cast<std::uint64_t>(node + 1 - location) * stride_ - initial_.priority[node] * power_of_5_[node];
      mask &= ~(std::uint64_t{1} << node);
      location = node + 1;
      order.push_back(node);
    }
    return order;
  }

 private:
  static int argmax(const double* row, std::uint64_t mask) {
    int best = std::countr_zero(mask);
    double best_value = row[best];
    for (mask &= mask - 1; mask != 0; mask &= mask - 1) {
      const int node = std::countr_zero(mask);
      if (row[node] > best_value) {
        best = node;
        best_value = row[node];
      }
    }
    return best;
  }

  int argmax_sum(std::uint64_t key, std::uint64_t mask) const {
    const double* a = q_a_.data() + key * n_;
    const double* b = q_b_.data() + key * n_;
    int best = std::countr_zero(mask);
    double best_value = a[best] + b[best];
    for (mask &= mask - 1; mask != 0; mask &= mask - 1) {
      const int node = std::countr_zero(mask);
      if (a[node] + b[node] > best_value) {
        best = node;
        best_value = a[node] + b[node];
      }
    }
    return best;
  }

  int n_;
  double alpha_;
  double gamma_;
  RevenueWeights weights_;
  State initial_;
  std::uint64_t initial_mask_ = 0;  // every node waits at the start
  std::vector<double> q_a_;
  std::vector<double> q_b_;
  std::vector<double> duration_s_;
  std::vector<double> energy_j_;
  std::uint64_t stride_ = 0;
  std::vector<std::uint64_t> power_of_5_;
};

}  // namespace uavsim::bench
