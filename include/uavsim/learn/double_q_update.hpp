#pragma once
// The Double DQN update on a batch of transitions (van Hasselt, Guez and Silver, "Deep Reinforcement
// Learning with Double Q-learning", AAAI 2016, eq. 4): the online network picks the next action, the
// target network values it. The equations are at the top of src/learn/double_q_update.cpp.
//
// With a margin l > 0 it adds, on the transitions marked as demonstrated, the large-margin loss of Deep
// Q-learning from Demonstrations (Hester et al., AAAI 2018, eq. 2), which makes the demonstrated action the
// network's greedy one by at least l.
//
// It owns nothing of the replay memory or the environment: the learner brings the two networks, Adam's
// state and a batch, and decides when to update the target (hard_update(), polyak_update()).

#include <span>
#include <vector>

#include "uavsim/nn/batch_runner.hpp"
#include "uavsim/nn/optim.hpp"
#include "uavsim/nn/set_q_network.hpp"
#include "uavsim/nn/worker_pool.hpp"

#pragma GCC visibility push(default)

namespace uavsim::learn {

/// B transitions (s, a, r, d, s'): s and s' are sets (the waiting nodes of a state and of the next one),
/// a the index of the taken item within s, r the reward, d the discount that multiplies the next state's
/// value (gamma^k for a k-step return, 0 at a terminal state). s' may be empty: its value is then 0.
template <typename Scalar>
struct TransitionBatch {
  /// An empty batch of sets with `item_features` features per item and `global_features` per set.
  TransitionBatch(int item_features, int global_features)
      : states(item_features, global_features), next_states(item_features, global_features) {}

  nn::SetBatch<Scalar> states;       ///< s, one set per transition, never empty
  nn::SetBatch<Scalar> next_states;  ///< s', one set per transition, possibly empty
  std::vector<int> actions;          ///< a, 0 <= a < |s|
  std::vector<Scalar> rewards;       ///< r
  std::vector<Scalar> discounts;     ///< d >= 0
  /// 1 where a is a demonstrator's action (the margin loss applies), else 0; B values like the others.
  std::vector<unsigned char> demonstrated;

  /// Appends a transition.
  void add(nn::ItemsRef<Scalar> state_items, nn::VectorRef<Scalar> state_globals, int action, Scalar reward,
           Scalar discount, nn::ItemsRef<Scalar> next_items, nn::VectorRef<Scalar> next_globals,
           bool is_demonstrated = false) {
    states.add_set(state_items, state_globals);
    next_states.add_set(next_items, next_globals);
    actions.push_back(action);
    rewards.push_back(reward);
    discounts.push_back(discount);
    demonstrated.push_back(is_demonstrated ? 1 : 0);
  }
  /// Removes every transition; the memory is kept.
  void clear() {
    states.clear();
    next_states.clear();
    actions.clear();
    rewards.clear();
    discounts.clear();
    demonstrated.clear();
  }
  int size() const { return states.set_count(); }  ///< B
};

/// The update's settings.
struct DoubleQConfig {
  double huber_delta = 1.0;        ///< the Huber loss's delta (> 0)
  double max_gradient_norm = 10.0; ///< the global gradient norm is clipped to this (> 0)
  int chunk_count = 8;             ///< chunks of a batch (1 .. 1024): fixes every sum's order, not the threads
  double margin = 0.0;             ///< l of the large-margin loss on demonstrated transitions (>= 0; 0: none)
  double margin_weight = 1.0;      ///< its weight lambda in the loss (>= 0)
  /// Throws InputError naming the first setting out of its range.
  void validate() const;
};

/// What one update measured, for learning curves.
struct UpdateStats {
  double loss = 0.0;               ///< mean over the batch of Huber(Q_online(s, a) - y)
  double gradient_norm = 0.0;      ///< the global gradient norm before clipping
  double mean_abs_td_error = 0.0;  ///< mean over the batch of |Q_online(s, a) - y|
  double margin_loss = 0.0;        ///< (1 / B) sum over demonstrated transitions of the margin loss (unweighted)
};

/// The Double DQN update: y = r + d Q_target(s', argmax_i Q_online(s', i)); loss = mean Huber(Q_online(s, a)
/// - y), plus lambda times the mean margin loss of the demonstrated transitions; backward; clip the global
/// gradient norm; one Adam step on the online network. Multi-threaded over the batch on a WorkerPool, with
/// results independent of the thread count.
template <typename Scalar>
class DoubleQUpdate {
 public:
  /// An update on `pool` (which must outlive it); throws InputError on bad settings.
  DoubleQUpdate(const DoubleQConfig& config, nn::WorkerPool& pool);

  const DoubleQConfig& config() const { return config_; }  ///< as constructed

  /// One update of `online` (target and Adam state given) on `batch`; returns its statistics. The two
  /// networks have the same configuration and Adam the online network's parameter count, else
  /// std::invalid_argument; a bad transition (an action outside s, an empty s, a negative discount, a
  /// batch of the wrong feature sizes or no transition) throws std::invalid_argument too.
  UpdateStats update(nn::SetQNetwork<Scalar>& online, const nn::SetQNetwork<Scalar>& target,
                     nn::Adam<Scalar>& adam, const TransitionBatch<Scalar>& batch);

  /// What update() would compute, without learning: Q_online(s, a) into `q_taken`, the targets y into
  /// `targets`, and a* = argmax_i Q_online(s', i) into `next_actions` (-1 for an empty s'); each B values.
  void evaluate(const nn::SetQNetwork<Scalar>& online, const nn::SetQNetwork<Scalar>& target,
                const TransitionBatch<Scalar>& batch, std::span<Scalar> q_taken, std::span<Scalar> targets,
                std::span<int> next_actions);

  /// The gradient of the last update(), after clipping (parameter_count() values).
  std::span<const Scalar> gradient() const { return gradient_; }

  /// target := online (a hard target update).
  static void hard_update(nn::SetQNetwork<Scalar>& target, const nn::SetQNetwork<Scalar>& online);
  /// target := tau online + (1 - tau) target, 0 <= tau <= 1 (Polyak averaging).
  static void polyak_update(nn::SetQNetwork<Scalar>& target, const nn::SetQNetwork<Scalar>& online, Scalar tau);

 private:
  struct Chunk {
    nn::SetQTape<Scalar> next_tape;   // s': the online network's pass, then the target's
    nn::SetQTape<Scalar> state_tape;  // s: the online network's pass, kept for the backward pass
    nn::SetQTape<Scalar> margin_tape; // s again for the margin loss: every item, then its argmax item
  };
  void check(const nn::SetQNetwork<Scalar>& online, const nn::SetQNetwork<Scalar>& target,
             const TransitionBatch<Scalar>& batch) const;
  // Runs the forward passes of chunk k (and its backward pass when `learn`).
  void run_chunk(int k, const nn::SetQNetwork<Scalar>& online, const nn::SetQNetwork<Scalar>& target,
                 const TransitionBatch<Scalar>& batch, bool learn);
  // Whether transitions [begin, begin + count) hold a demonstrated one and the margin loss is on.
  bool margin_applies(const TransitionBatch<Scalar>& batch, std::size_t begin, std::size_t count) const;
  // Adds chunk k's margin loss and its gradient (dq_ at the demonstrated actions, a pass at the maximisers).
  void add_margin_loss(int k, const nn::SetQNetwork<Scalar>& online, const TransitionBatch<Scalar>& batch);

  DoubleQConfig config_;
  nn::WorkerPool& pool_;
  std::vector<int> bounds_;
  std::vector<Chunk> chunks_;
  std::vector<std::vector<Scalar>> chunk_gradients_;  // one per chunk, added in chunk order
  std::vector<Scalar> gradient_;
  // Per transition, batch order:
  std::vector<Scalar> q_next_all_;  // Q_online(s', i) for every item of every s'
  std::vector<int> next_actions_;   // a*
  std::vector<Scalar> q_next_;      // Q_target(s', a*)
  std::vector<Scalar> q_taken_;     // Q_online(s, a)
  std::vector<Scalar> targets_;     // y
  std::vector<Scalar> dq_;          // dLoss/dQ_online(s, a)
  std::vector<Scalar> losses_;      // Huber(Q_online(s, a) - y)
  std::vector<Scalar> q_state_all_; // Q_online(s, i) for every item of every s (margin loss only)
  std::vector<int> margin_actions_; // argmax_i Q_online(s, i) + l [i != a]
  std::vector<Scalar> margin_losses_;  // that max minus Q_online(s, a), 0 if not demonstrated
  std::vector<Scalar> dq_margin_;   // dLoss/dQ_online(s, margin action)
  std::vector<Scalar> q_margin_;    // Q_online(s, margin action)
};

extern template class DoubleQUpdate<float>;
extern template class DoubleQUpdate<double>;

}  // namespace uavsim::learn

#pragma GCC visibility pop
