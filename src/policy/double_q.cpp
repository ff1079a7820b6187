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
                             Rng& rng)
    : learning_(learning), selector_(selector), rng_(rng), table_a_(checked_state_count(problem), problem.node_count()),
      table_b_(problem.state_count(), problem.node_count()) {}

void DoubleQPolicy::begin_episode(const EpisodeContext& context) {
  epsilon_ = context.epsilon;
  next_is_a_ = true;  // Algorithm 1: "Set Q-Selector = A" at the start of each episode
}

int DoubleQPolicy::choose(const State& state) {
  if (selector_ == Selector::random) {
    return epsilon_greedy(state, epsilon_, rng_, [&] {
      const double* a = table_a_.find(state.key);
      const double* b = table_b_.find(state.key);
      if (a != nullptr && b != nullptr) return best_waiting_node_by(state, [&](int node) { return a[node] + b[node]; });
      if (a == nullptr && b == nullptr) return best_waiting_node(state, nullptr);
      return best_waiting_node(state, a != nullptr ? a : b);
    });
  }
  acting_on_a_ = next_is_a_;
  next_is_a_ = !next_is_a_;  // Algorithm 1 toggles after every step, learning or not
  const QTable& acting = acting_on_a_ ? table_a_ : table_b_;
  return epsilon_greedy(state, epsilon_, rng_, [&] { return best_waiting_node(state, acting.find(state.key)); });
}

void DoubleQPolicy::learn(const Transition& t) {
  const bool update_a = selector_ == Selector::random ? rng_.coin() : acting_on_a_;
  QTable& updated = update_a ? table_a_ : table_b_;
  const QTable& other = update_a ? table_b_ : table_a_;
  double target = t.revenue;
  if (!DecisionProblem::is_terminal(t.to)) {
    const int best = best_waiting_node(t.to, updated.find(t.to.key));  // eq. 3 or 4
    const double* bootstrap = other.find(t.to.key);
    target += learning_.gamma * (bootstrap ? bootstrap[best] : 0.0);
  }
  double& q = updated.values(t.from.key)[t.action];  // eq. 1 or 2
  q += learning_.alpha * (target - q);
}

namespace {
const PolicyRegistrar kDoubleQ{
    {"double-q",
     "tabular Double Q-learning, the paper's method ([double_q] selector; [training] schedule, alpha, gamma)",
     {{"selector", "random",
       "random: fair coin per update, act on Q_A + Q_B (van Hasselt 2010); alternate: Algorithm 1 as printed"}},
     [](const PolicyContext& c) {
       const std::string& selector = c.options.choice("selector", {"random", "alternate"});
       return std::make_unique<DoubleQPolicy>(
           c.problem, c.learning, selector == "random" ? DoubleQPolicy::Selector::random : DoubleQPolicy::Selector::alternate,
           c.rng);
     }}};
}  // namespace

}  // namespace uavsim
