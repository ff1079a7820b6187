#pragma once
// Tabular Q-learning (Watkins 1989; Sutton and Barto, Sec. 6.5) with epsilon-greedy exploration: one
// table, Q(s,a) <- (1 - alpha) Q(s,a) + alpha (R + gamma max_a' Q(s',a')). The single-table counterpart of
// double-q, for comparison.

#include "uavsim/common/rng.hpp"
#include "uavsim/policy/policy.hpp"
#include "uavsim/policy/q_table.hpp"
#include "uavsim/policy/registry.hpp"

namespace uavsim {

/// Single-table Q-learning; registered as "q-learning".
class QLearningPolicy final : public Policy {
 public:
  /// The table at zero; all randomness from `rng`, which must outlive the policy.
  QLearningPolicy(const DecisionProblem& problem, const LearningParams& learning, Rng& rng);

  bool learns() const override { return true; }
  void begin_episode(const EpisodeContext& context) override { epsilon_ = context.epsilon; }
  int choose(const State& state) override;
  void learn(const Transition& transition) override;

  const QTable& table() const { return table_; }  ///< Q

 private:
  LearningParams learning_;
  Rng& rng_;
  QTable table_;
  double epsilon_ = 0.0;
};

}  // namespace uavsim
