#include "uavsim/policy/q_learning.hpp"

#include "uavsim/common/errors.hpp"
#include "uavsim/policy/action_selection.hpp"

namespace uavsim {

namespace {
void require_keyed(const DecisionProblem& problem, const char* policy) {
  if (!problem.keyed()) {
    throw InputError(std::string(policy) + " is tabular and takes at most " + std::to_string(kMaxKeyedNodes) +
                     " nodes; the scenario has " + std::to_string(problem.node_count()));
  }
}
}  // namespace

QLearningPolicy::QLearningPolicy(const DecisionProblem& problem, const LearningParams& learning, Rng& rng)
    : learning_(learning), rng_(rng),
      table_((require_keyed(problem, "q-learning"), problem.state_count()), problem.node_count()) {}

int QLearningPolicy::choose(const State& state) {
  return epsilon_greedy(state, epsilon_, rng_, [&] { return best_waiting_node(state, table_.at(row_of(state.key))); });
}

void QLearningPolicy::learn(const Transition& t) {
  const QTable::Row from = row_of(t.from.key);
  double target = t.revenue;
  if (!DecisionProblem::is_terminal(t.to)) {
    const double* next = table_.at(row_of(t.to.key));  // stores s': the next decision's row
    target += learning_.gamma * next[best_waiting_node(t.to, next)];
  }
  double& q = table_.at(from)[t.action];
  q += learning_.alpha * (target - q);
}

namespace {
const PolicyRegistrar kQLearning{
    {"q-learning", "tabular Q-learning, one table, epsilon-greedy ([training] schedule, alpha, gamma)", {},
     [](const PolicyContext& c) { return std::make_unique<QLearningPolicy>(c.problem, c.learning, c.rng); }}};
}  // namespace

}  // namespace uavsim
