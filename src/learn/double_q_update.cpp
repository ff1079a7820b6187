// Double DQN (van Hasselt, Guez and Silver 2016, eq. 4) on a batch of B transitions (s_b, a_b, r_b, d_b, s'_b):
//
//   a*_b = argmax_i Q_online(s'_b, i)               (the first item on a tie)
//   y_b  = r_b + d_b Q_target(s'_b, a*_b)           (y_b = r_b when s'_b is empty; no gradient through y_b)
//   L    = (1 / B) sum_b Huber_delta(Q_online(s_b, a_b) - y_b)
//   g    = dL/dtheta_online,  g <- g min(1, max_norm / ||g||),  then one Adam step on theta_online.
//
// With a margin l > 0, the transitions marked as demonstrated (a_b the demonstrator's action) add the
// large-margin loss of DQfD (Hester et al. 2018, eq. 2), weighted by lambda:
//
//   J_E(b) = max_i [Q_online(s_b, i) + l [i != a_b]] - Q_online(s_b, a_b)   (>= 0; 0 once a_b leads by l)
//   L     += lambda (1 / B) sum_{b demonstrated} J_E(b)
//
// whose gradient is +lambda / B at the maximising item and -lambda / B at a_b (nothing when they coincide).
//
// The online network picks a*, the target network values it: the max of the target network alone
// over-estimates (van Hasselt 2010). The batch is split into fixed chunks (chunk_bounds() on both s and s'),
// each chunk runs its three forward passes and its backward pass on one worker, and the chunks' gradients
// are added in chunk order: the update is the same with any thread count.

#include "uavsim/learn/double_q_update.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "uavsim/common/errors.hpp"

namespace uavsim::learn {

void DoubleQConfig::validate() const {
  if (!(huber_delta > 0.0) || !std::isfinite(huber_delta)) {
    throw InputError("ddqn.huber_delta = " + std::to_string(huber_delta) + ": must be > 0");
  }
  if (!(max_gradient_norm > 0.0) || !std::isfinite(max_gradient_norm)) {
    throw InputError("ddqn.max_gradient_norm = " + std::to_string(max_gradient_norm) + ": must be > 0");
  }
  if (chunk_count < 1 || chunk_count > 1024) {
    throw InputError("ddqn.chunk_count = " + std::to_string(chunk_count) + ": must be in [1, 1024]");
  }
  if (!(margin >= 0.0) || !std::isfinite(margin)) {
    throw InputError("ddqn.margin = " + std::to_string(margin) + ": must be >= 0");
  }
  if (!(margin_weight >= 0.0) || !std::isfinite(margin_weight)) {
    throw InputError("ddqn.margin_weight = " + std::to_string(margin_weight) + ": must be >= 0");
  }
}

template <typename Scalar>
DoubleQUpdate<Scalar>::DoubleQUpdate(const DoubleQConfig& config, nn::WorkerPool& pool) : config_(config), pool_(pool) {
  config_.validate();
  chunks_.resize(static_cast<std::size_t>(config_.chunk_count));
  chunk_gradients_.resize(static_cast<std::size_t>(config_.chunk_count));
}

template <typename Scalar>
void DoubleQUpdate<Scalar>::check(const nn::SetQNetwork<Scalar>& online, const nn::SetQNetwork<Scalar>& target,
                                  const TransitionBatch<Scalar>& batch) const {
  if (!(online.config() == target.config())) {
    throw std::invalid_argument("Double DQN: the online and target networks have different configurations");
  }
  const auto& config = online.config();
  if (batch.states.item_features() != config.item_features || batch.states.global_features() != config.global_features ||
      batch.next_states.item_features() != config.item_features ||
      batch.next_states.global_features() != config.global_features) {
    throw std::invalid_argument("Double DQN: a batch of other feature sizes than the network's");
  }
  const int size = batch.size();
  const auto n = static_cast<std::size_t>(size);
  if (size < 1 || batch.next_states.set_count() != size || batch.actions.size() != n || batch.rewards.size() != n ||
      batch.discounts.size() != n || batch.demonstrated.size() != n) {
    throw std::invalid_argument("Double DQN: a batch of " + std::to_string(size) + " states, " +
                                std::to_string(batch.next_states.set_count()) + " next states, " +
                                std::to_string(batch.actions.size()) + " actions, " + std::to_string(batch.rewards.size()) +
                                " rewards and " + std::to_string(batch.discounts.size()) + " discounts");
  }
  for (int b = 0; b < size; ++b) {
    const int m = batch.states.item_count(b), a = batch.actions[static_cast<std::size_t>(b)];
    if (a < 0 || a >= m) {
      throw std::invalid_argument("Double DQN: transition " + std::to_string(b) + " takes item " + std::to_string(a) +
                                  " of a state of " + std::to_string(m) + " items");
    }
    const Scalar d = batch.discounts[static_cast<std::size_t>(b)];
    if (!(d >= Scalar(0)) || !std::isfinite(d)) {
      throw std::invalid_argument("Double DQN: transition " + std::to_string(b) + " has discount " + std::to_string(d) +
                                  ", must be >= 0");
    }
  }
}

namespace {

// Q of every item of sets [first, last) of `sets` into their slice of `values` (one value per item of the
// whole batch, in batch order).
template <typename Scalar>
void forward_every_item(const nn::SetQNetwork<Scalar>& network, const nn::SetBatch<Scalar>& sets, int first, int last,
                        nn::SetQTape<Scalar>& tape, std::vector<Scalar>& values) {
  const auto offsets = sets.offsets();
  const auto item_begin = static_cast<std::size_t>(offsets[first]);
  const auto item_end = static_cast<std::size_t>(offsets[last]);
  network.forward_all(sets, first, last, tape, std::span<Scalar>(values).subspan(item_begin, item_end - item_begin));
}

}  // namespace

template <typename Scalar>
void DoubleQUpdate<Scalar>::run_chunk(int k, const nn::SetQNetwork<Scalar>& online,
                                      const nn::SetQNetwork<Scalar>& target, const TransitionBatch<Scalar>& batch,
                                      bool learn) {
  const auto chunk = static_cast<std::size_t>(k);
  const int first = bounds_[chunk], last = bounds_[chunk + 1];
  const auto begin = static_cast<std::size_t>(first), count = static_cast<std::size_t>(last - first);
  if (learn) chunk_gradients_[chunk].assign(online.parameter_count(), Scalar(0));
  if (count == 0) return;
  Chunk& c = chunks_[chunk];

  // a* from the online network over every item of s'.
  const auto next_offsets = batch.next_states.offsets();
  forward_every_item(online, batch.next_states, first, last, c.next_tape, q_next_all_);
  for (int b = first; b < last; ++b) {
    const int i0 = next_offsets[b], i1 = next_offsets[b + 1];
    int best = i1 > i0 ? 0 : -1;
    for (int i = i0 + 1; i < i1; ++i) {
      if (q_next_all_[static_cast<std::size_t>(i)] > q_next_all_[static_cast<std::size_t>(i0 + best)]) best = i - i0;
    }
    next_actions_[static_cast<std::size_t>(b)] = best;
  }

  // y from the target network at a*.
  target.forward_chosen(batch.next_states, first, last, std::span<const int>(next_actions_).subspan(begin, count),
                        c.next_tape, std::span<Scalar>(q_next_).subspan(begin, count));
  for (std::size_t b = begin; b < begin + count; ++b) {
    targets_[b] = next_actions_[b] < 0 ? batch.rewards[b] : batch.rewards[b] + batch.discounts[b] * q_next_[b];
  }

  // Q_online(s, a), kept for the backward pass.
  online.forward_chosen(batch.states, first, last, std::span<const int>(batch.actions).subspan(begin, count),
                        c.state_tape, std::span<Scalar>(q_taken_).subspan(begin, count));
  if (!learn) return;
  const auto delta = static_cast<Scalar>(config_.huber_delta);
  const Scalar per_transition = Scalar(1) / static_cast<Scalar>(batch.size());
  for (std::size_t b = begin; b < begin + count; ++b) {
    const Scalar td = q_taken_[b] - targets_[b];
    losses_[b] = nn::huber(td, delta);
    dq_[b] = nn::huber_gradient(td, delta) * per_transition;
    margin_losses_[b] = Scalar(0);
  }
  if (margin_applies(batch, begin, count)) add_margin_loss(k, online, batch);
  online.backward_chosen(c.state_tape, std::span<const Scalar>(dq_).subspan(begin, count), chunk_gradients_[chunk]);
}

template <typename Scalar>
bool DoubleQUpdate<Scalar>::margin_applies(const TransitionBatch<Scalar>& batch, std::size_t begin,
                                           std::size_t count) const {
  if (config_.margin <= 0.0) return false;
  for (std::size_t b = begin; b < begin + count; ++b) {
    if (batch.demonstrated[b] != 0) return true;
  }
  return false;
}

template <typename Scalar>
void DoubleQUpdate<Scalar>::add_margin_loss(int k, const nn::SetQNetwork<Scalar>& online,
                                            const TransitionBatch<Scalar>& batch) {
  const auto chunk = static_cast<std::size_t>(k);
  const int first = bounds_[chunk], last = bounds_[chunk + 1];
  const auto begin = static_cast<std::size_t>(first), count = static_cast<std::size_t>(last - first);
  Chunk& c = chunks_[chunk];
  const auto offsets = batch.states.offsets();
  forward_every_item(online, batch.states, first, last, c.margin_tape, q_state_all_);
  const auto margin = static_cast<Scalar>(config_.margin);
  const Scalar weight = static_cast<Scalar>(config_.margin_weight) / static_cast<Scalar>(batch.size());
  bool any = false;
  for (int b = first; b < last; ++b) {
    const auto t = static_cast<std::size_t>(b);
    margin_actions_[t] = batch.actions[t];
    dq_margin_[t] = Scalar(0);
    if (batch.demonstrated[t] == 0) continue;
    const Scalar* q = q_state_all_.data() + offsets[b];
    const int m = offsets[b + 1] - offsets[b], expert = batch.actions[t];
    int best = expert;
    Scalar best_value = q[expert];
    for (int i = 0; i < m; ++i) {
      if (i != expert && q[i] + margin > best_value) {
        best = i;
        best_value = q[i] + margin;
      }
    }
    margin_losses_[t] = best_value - q[expert];
    if (best == expert) continue;
    margin_actions_[t] = best;
    dq_margin_[t] = weight;
    dq_[t] -= weight;
    any = true;
  }
  if (!any) return;
  // The maximising items' pass, for its tape (their values are known already).
  online.forward_chosen(batch.states, first, last, std::span<const int>(margin_actions_).subspan(begin, count),
                        c.margin_tape, std::span<Scalar>(q_margin_).subspan(begin, count));
  online.backward_chosen(c.margin_tape, std::span<const Scalar>(dq_margin_).subspan(begin, count),
                         chunk_gradients_[chunk]);
}

template <typename Scalar>
UpdateStats DoubleQUpdate<Scalar>::update(nn::SetQNetwork<Scalar>& online, const nn::SetQNetwork<Scalar>& target,
                                          nn::Adam<Scalar>& adam, const TransitionBatch<Scalar>& batch) {
  check(online, target, batch);
  if (adam.parameter_count() != online.parameter_count()) {
    throw std::invalid_argument("Double DQN: Adam has " + std::to_string(adam.parameter_count()) +
                                " parameters, the network " + std::to_string(online.parameter_count()));
  }
  const auto n = static_cast<std::size_t>(batch.size());
  q_next_all_.resize(static_cast<std::size_t>(batch.next_states.item_count()));
  next_actions_.resize(n);
  q_next_.resize(n);
  q_taken_.resize(n);
  targets_.resize(n);
  dq_.resize(n);
  losses_.resize(n);
  q_state_all_.resize(static_cast<std::size_t>(batch.states.item_count()));
  margin_actions_.resize(n);
  margin_losses_.resize(n);
  dq_margin_.resize(n);
  q_margin_.resize(n);
  gradient_.resize(online.parameter_count());
  nn::chunk_bounds(batch.states.offsets(), batch.next_states.offsets(), config_.chunk_count, bounds_);
  pool_.run(config_.chunk_count, [&](int k) { run_chunk(k, online, target, batch, true); });
  nn::add_in_order<Scalar>(pool_, chunk_gradients_, gradient_);

  UpdateStats stats;
  double loss = 0.0, abs_td = 0.0, margin_loss = 0.0;
  for (std::size_t b = 0; b < n; ++b) {  // in batch order: the same sums with any thread count
    loss += static_cast<double>(losses_[b]);
    abs_td += std::abs(static_cast<double>(q_taken_[b]) - static_cast<double>(targets_[b]));
    margin_loss += static_cast<double>(margin_losses_[b]);
  }
  stats.loss = loss / static_cast<double>(n);
  stats.margin_loss = margin_loss / static_cast<double>(n);
  stats.mean_abs_td_error = abs_td / static_cast<double>(n);
  stats.gradient_norm = nn::clip_global_norm(std::span<Scalar>(gradient_), config_.max_gradient_norm);
  adam.step(online.parameters(), gradient_);
  return stats;
}

template <typename Scalar>
void DoubleQUpdate<Scalar>::evaluate(const nn::SetQNetwork<Scalar>& online, const nn::SetQNetwork<Scalar>& target,
                                     const TransitionBatch<Scalar>& batch, std::span<Scalar> q_taken,
                                     std::span<Scalar> targets, std::span<int> next_actions) {
  check(online, target, batch);
  const auto n = static_cast<std::size_t>(batch.size());
  if (q_taken.size() != n || targets.size() != n || next_actions.size() != n) {
    throw std::invalid_argument("Double DQN: evaluate writes " + std::to_string(n) + " values into spans of " +
                                std::to_string(q_taken.size()) + ", " + std::to_string(targets.size()) + " and " +
                                std::to_string(next_actions.size()));
  }
  q_next_all_.resize(static_cast<std::size_t>(batch.next_states.item_count()));
  next_actions_.resize(n);
  q_next_.resize(n);
  q_taken_.resize(n);
  targets_.resize(n);
  nn::chunk_bounds(batch.states.offsets(), batch.next_states.offsets(), config_.chunk_count, bounds_);
  pool_.run(config_.chunk_count, [&](int k) { run_chunk(k, online, target, batch, false); });
  std::copy(q_taken_.begin(), q_taken_.end(), q_taken.begin());
  std::copy(targets_.begin(), targets_.end(), targets.begin());
  std::copy(next_actions_.begin(), next_actions_.end(), next_actions.begin());
}

template <typename Scalar>
void DoubleQUpdate<Scalar>::hard_update(nn::SetQNetwork<Scalar>& target, const nn::SetQNetwork<Scalar>& online) {
  target.copy_from(online);
}

template <typename Scalar>
void DoubleQUpdate<Scalar>::polyak_update(nn::SetQNetwork<Scalar>& target, const nn::SetQNetwork<Scalar>& online,
                                          Scalar tau) {
  target.blend_from(online, tau);
}

template class DoubleQUpdate<float>;
template class DoubleQUpdate<double>;

}  // namespace uavsim::learn
