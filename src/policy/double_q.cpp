#include "uavsim/policy/double_q.hpp"

#include "uavsim/common/errors.hpp"
#include "uavsim/policy/action_selection.hpp"

namespace uavsim {

namespace {
std::uint64_t checked_state_count(const DecisionProblem& problem) {
  if (!problem.keyed()) {
    throw InputError("double-q is tabular and takes at most " + std::to_string(kMaxKeyedNodes) +
                     " nodes; the scenario has " + std::to_string(problem.node_count()));
  }
  return problem.state_count();
}
}  // namespace

DoubleQPolicy::DoubleQPolicy(const DecisionProblem& problem, const LearningParams& learning, Selector selector,
                             Rng& rng, std::size_t dense_limit_bytes)
    : n_(problem.node_count()), learning_(learning), selector_(selector), rng_(rng),
      table_(checked_state_count(problem), 2 * problem.node_count(), dense_limit_bytes) {}

void DoubleQPolicy::begin_episode(const EpisodeContext& context) {
  epsilon_ = context.epsilon;
  next_is_a_ = true;  // Algorithm 1: "Set Q-Selector = A" at the start of each episode
}

int DoubleQPolicy::choose(const State& state) {
  if (selector_ == Selector::random) {
    return epsilon_greedy(state, epsilon_, rng_, [&] {
      const double* q = table_.at(row_of(state.key));
      return best_waiting_node_by(state, [q, n = n_](int node) { return q[node] + q[n + node]; });
    });
  }
  acting_on_a_ = next_is_a_;
  next_is_a_ = !next_is_a_;  // Algorithm 1 toggles after every step, learning or not
  return epsilon_greedy(state, epsilon_, rng_, [&] {
    return best_waiting_node(state, table_.at(row_of(state.key)) + (acting_on_a_ ? 0 : n_));
  });
}

void DoubleQPolicy::learn(const Transition& t) {
  const QTable::Row from = row_of(t.from.key);
  const bool update_a = selector_ == Selector::random ? rng_.coin() : acting_on_a_;
  // Where the updated table's values start in a row, and the other's: arithmetic, not a branch on the coin,
  // which no processor predicts.
  const int updated = static_cast<int>(!update_a) * n_;
  const int other = n_ - updated;
  double target = t.revenue;
  if (!DecisionProblem::is_terminal(t.to)) {
    const double* next = table_.at(row_of(t.to.key));   // stores s' (next to s): the next decision's row
    const int best = best_waiting_node(t.to, next + updated);  // eq. 3 or 4
    target += learning_.gamma * next[other + best];
  }
  double& q = table_.at(from)[updated + t.action];  // eq. 1 or 2
  q += learning_.alpha * (target - q);
}

namespace {
const PolicyRegistrar kDoubleQ{
    {"double-q",
     "tabular Double Q-learning, the paper's method ([double_q] selector; [training] schedule, alpha, gamma)",
     {PolicyOption::choice(
         "selector", "random",
         "random: fair coin per update, act on Q_A + Q_B (van Hasselt 2010); alternate: Algorithm 1 as printed",
         {"random", "alternate"})},
     [](const PolicyContext& c) {
       const std::string& selector = c.options.choice("selector");
       return std::make_unique<DoubleQPolicy>(
           c.problem, c.learning, selector == "random" ? DoubleQPolicy::Selector::random : DoubleQPolicy::Selector::alternate,
           c.rng);
     }}};
}  // namespace

}  // namespace uavsim
