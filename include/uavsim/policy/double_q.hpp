#pragma once
// Tabular Double Q-learning (van Hasselt, "Double Q-learning", NIPS 2010; the paper's eqs. 1-4 and
// Algorithm 1). Two tables; the one updated bootstraps on the other at the argmax of its own:
//
//   Q_A(s,a) <- (1 - alpha) Q_A(s,a) + alpha (R + gamma Q_B(s', a*)),  a* = argmax_a Q_A(s',a)   (1), (3)
//   Q_B(s,a) <- (1 - alpha) Q_B(s,a) + alpha (R + gamma Q_A(s', b*)),  b* = argmax_a Q_B(s',a)   (2), (4)
//
// Which table a step updates, and which table the behaviour policy reads, is the selector:
// - Selector::random (default): a fair coin at each update; epsilon-greedy on Q_A + Q_B (van Hasselt).
// - Selector::alternate: Algorithm 1 as printed: A at the start of each episode, toggled after every
//   step, epsilon-greedy on the selected table, which is also the one updated. Q_A then only learns states
//   at even depths and Q_B at odd ones, so the argmax in (3)-(4) reads a table that never learned s' and
//   the target picks an arbitrary action: it reaches the optimum far less often (docs/model.md).
//
// Q_A and Q_B share one QTable: a state's row holds Q_A's n values then Q_B's, so one look-up serves both.
// The row of the state the UAV is in is remembered from one call to the next (the next state of a step
// is the state of the next decision): a step costs one look-up.

#include "uavsim/common/rng.hpp"
#include "uavsim/policy/policy.hpp"
#include "uavsim/policy/q_table.hpp"
#include "uavsim/policy/registry.hpp"

namespace uavsim {

/// Double Q-learning, eqs. 1-4 of the paper; registered as "double-q", options in [double_q].
class DoubleQPolicy final : public Policy {
 public:
  /// Which table a step updates: a fair coin (van Hasselt), or A/B alternating (Algorithm 1 as printed).
  enum class Selector { random, alternate };

  /// Both tables at zero; all randomness from `rng`, which must outlive the policy. The Q-table is dense
  /// while it fits in `dense_limit_bytes` (QTable).
  DoubleQPolicy(const DecisionProblem& problem, const LearningParams& learning, Selector selector, Rng& rng,
                std::size_t dense_limit_bytes = QTable::kDefaultDenseLimitBytes);

  bool learns() const override { return true; }
  void begin_episode(const EpisodeContext& context) override;
  int choose(const State& state) override;
  void learn(const Transition& transition) override;

  /// Q_A(key, .) and Q_B(key, .): n values each, or nullptr for a state never stored (all zeros).
  const double* q_a(std::uint64_t key) const { return table_.find(key); }
  /// Q_B(key, .), as q_a().
  const double* q_b(std::uint64_t key) const {
    const double* row = table_.find(key);
    return row == nullptr ? nullptr : row + n_;
  }
  const QTable& table() const { return table_; }  ///< both tables: a row is Q_A's n values, then Q_B's
  /// The table to save and load: "Q_A,Q_B", a row of Q_A's n values then Q_B's.
  std::vector<LearnedTable> learned() const override { return {table_.learned("Q_A,Q_B")}; }
  void load_learned(const std::vector<LearnedTable>& tables) override { table_.load(tables.at(0)); }
  Selector selector() const { return selector_; }  ///< as constructed

 private:
  QTable::Row row_of(std::uint64_t key) { return last_row_.row(table_, key); }

  int n_;
  LearningParams learning_;
  Selector selector_;
  Rng& rng_;
  QTable table_;            // row: Q_A(s, 0..n-1), then Q_B(s, 0..n-1)
  LastRow last_row_;  // of table_
  double epsilon_ = 0.0;
  bool next_is_a_ = true;   // alternate: the table the next step selects
  bool acting_on_a_ = true; // alternate: the table the current step selected
};

}  // namespace uavsim
