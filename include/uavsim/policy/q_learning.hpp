#pragma once
// Tabular Q-learning (Watkins 1989; Sutton and Barto, Sec. 6.5) with epsilon-greedy exploration: one
// table, Q(s,a) <- (1 - alpha) Q(s,a) + alpha (R + gamma max_a' Q(s',a')). The single-table counterpart of
// double-q, for comparison. As in double-q, the row of the state the UAV is in is remembered from one
// call to the next: a step costs one look-up.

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

  /// The table to save and load: Q.
  std::vector<LearnedTable> learned() const override { return {table_.learned("Q")}; }
  void load_learned(const std::vector<LearnedTable>& tables) override { table_.load(tables.at(0)); }

  const QTable& table() const { return table_; }  ///< Q

 private:
  QTable::Row row_of(std::uint64_t key) { return last_row_.row(table_, key); }

  LearningParams learning_;
  Rng& rng_;
  QTable table_;
  LastRow last_row_;  // of table_
  double epsilon_ = 0.0;
};

}  // namespace uavsim
