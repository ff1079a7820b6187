#include "uavsim/policy/ddqn/learner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "uavsim/common/errors.hpp"

namespace uavsim {

namespace {

DdqnLearningSettings completed(DdqnLearningSettings settings) {
  settings.network.item_features = DdqnFeatures::kNodeFeatures;
  settings.network.global_features = DdqnFeatures::kStateFeatures;
  settings.network.validate();
  return settings;
}

nn::AdamConfig adam_config(const DdqnLearningSettings& settings) {
  nn::AdamConfig config;
  config.learning_rate = settings.learning_rate;
  return config;
}

// Two states give the same network inputs: the features read the location, the clock (a sensing node's
// data grows with it), the waiting set with its priorities and the start data.
bool same_inputs(const State& a, const State& b) {
  return a.location == b.location && a.time_s == b.time_s && a.priority_sum == b.priority_sum &&
         a.start_bytes == b.start_bytes && a.priority == b.priority;
}

learn::DoubleQConfig update_config(const DdqnLearningSettings& settings) {
  learn::DoubleQConfig config;
  config.huber_delta = settings.huber_delta;
  config.max_gradient_norm = settings.max_gradient_norm;
  config.margin = settings.margin;
  config.margin_weight = settings.margin_weight;
  return config;
}

}  // namespace

DdqnLearner::DdqnLearner(const DdqnLearningSettings& settings, Rng& rng)
    : settings_(completed(settings)), rng_(rng), online_(settings_.network, rng), target_(online_),
      adam_(online_.parameter_count(), adam_config(settings_)), pool_(settings_.threads),
      update_(update_config(settings_), pool_),
      batch_(DdqnFeatures::kNodeFeatures, DdqnFeatures::kStateFeatures) {
  if (settings_.batch < 1 || settings_.replay_capacity < settings_.batch || settings_.n_step < 1 ||
      settings_.train_every < 1 || settings_.steps < 1) {
    throw InputError("ddqn: batch, replay capacity (>= batch), n_step, train_every and steps must be >= 1");
  }
  if (settings_.feature_cache_mb < 0 || settings_.feature_cache_mb > kMaxFeatureCacheMb) {
    throw SettingError("ddqn.feature_cache_mb", std::to_string(settings_.feature_cache_mb),
                       "must be in 0.." + std::to_string(kMaxFeatureCacheMb) + " (0: no cache)");
  }
  replay_.reserve(static_cast<std::size_t>(std::min(settings_.replay_capacity, 1 << 20)));
}

void DdqnLearner::start_from(std::span<const float> parameters) {
  if (steps_ != 0) throw std::logic_error("DdqnLearner::start_from after the first step");
  if (parameters.size() != online_.parameter_count()) {
    throw InputError("the initial network has " + std::to_string(parameters.size()) + " parameters; this one has " +
                     std::to_string(online_.parameter_count()));
  }
  online_.set_parameters(parameters);
  target_.set_parameters(parameters);
}

double DdqnLearner::epsilon() const {
  const double fall_steps = settings_.epsilon_fraction * static_cast<double>(settings_.steps);
  if (fall_steps <= 0.0 || steps_ >= fall_steps) return settings_.epsilon_end;
  return settings_.epsilon_start + (settings_.epsilon_end - settings_.epsilon_start) * (steps_ / fall_steps);
}

double DdqnLearner::learning_rate() const {
  const double progress = std::min(1.0, static_cast<double>(steps_) / static_cast<double>(settings_.steps));
  return settings_.learning_rate + (settings_.final_learning_rate - settings_.learning_rate) * progress;
}

std::shared_ptr<const DdqnStateInputs> DdqnLearner::inputs_of(const State& state) {
  const long budget_bytes = settings_.feature_cache_mb << 20;
  const long bytes = static_cast<long>(sizeof(DdqnStateInputs) +
                                       (static_cast<std::size_t>(state.waiting_count) * DdqnFeatures::kNodeFeatures +
                                        DdqnFeatures::kStateFeatures) * sizeof(float));
  if (*cached_input_bytes_ + bytes > budget_bytes) return nullptr;
  auto inputs = std::make_unique<DdqnStateInputs>();
  layout_->features.compute(state, nodes_, inputs->node_features, inputs->state_features);
  *cached_input_bytes_ += bytes;
  return {inputs.release(), [counter = cached_input_bytes_, bytes](const DdqnStateInputs* p) {
            *counter -= bytes;
            delete p;
          }};
}

const DdqnStateInputs& DdqnLearner::inputs_for(const DdqnReplayEntry& entry, bool from) {
  const std::shared_ptr<const DdqnStateInputs>& cached = from ? entry.from_inputs : entry.to_inputs;
  if (cached) return *cached;
  entry.layout->features.compute(from ? entry.from : entry.to, nodes_, scratch_.node_features, scratch_.state_features);
  return scratch_;
}

void DdqnLearner::observe(const std::shared_ptr<const DdqnLayout>& layout, const State& from, int action,
                          double revenue, const State& to, bool demonstrated) {
  if (layout != layout_) {
    pending_.clear();  // a new layout without end_episode(): the steps of the old one go unstored
    layout_ = layout;
    last_to_inputs_.reset();
  }
  // Within an episode `from` is the last step's `to`: its inputs are computed already.
  std::shared_ptr<const DdqnStateInputs> from_inputs =
      last_to_inputs_ && same_inputs(from, last_to_) ? last_to_inputs_ : inputs_of(from);
  pending_.push_back(Pending{from, action, revenue, layout->features.reward_scale(from), demonstrated,
                             std::move(from_inputs)});
  last_to_ = to;
  last_to_inputs_ = inputs_of(to);
  ++steps_;
  const bool terminal = DecisionProblem::is_terminal(to);
  if (terminal) {
    while (!pending_.empty()) store(true);
  } else if (static_cast<int>(pending_.size()) == settings_.n_step) {
    store(false);
  }
  if (static_cast<int>(replay_.size()) >= std::max(settings_.learning_starts, settings_.batch) &&
      steps_ % settings_.train_every == 0) {
    update();
  }
}

void DdqnLearner::end_episode() {
  // After a terminal step observe() has flushed everything; cut short, the last steps bootstrap.
  while (!pending_.empty()) store(false);
}

void DdqnLearner::store(bool terminal_flush) {
  // The oldest pending step's N-step transition: its return over the pending steps, bootstrapped at the
  // last observed state.
  const Pending& first = pending_.front();
  double discounted = 0.0;
  double discount = 1.0;
  for (const Pending& p : pending_) {
    discounted += discount * p.revenue;
    discount *= settings_.gamma;
  }
  int action_row = 0;  // the action's row: the waiting nodes below it
  for (int node = 0; node < first.action; ++node) action_row += DecisionProblem::is_waiting(first.from, node);
  DdqnReplayEntry entry{layout_, first.from, first.action, static_cast<float>(discounted / first.scale),
              terminal_flush ? 0.0f
                             : static_cast<float>(discount * layout_->features.reward_scale(last_to_) / first.scale),
              last_to_, first.demonstrated, action_row, first.inputs, last_to_inputs_};
  if (static_cast<int>(replay_.size()) < settings_.replay_capacity) {
    replay_.push_back(std::move(entry));
  } else {
    replay_[replay_next_] = std::move(entry);
    replay_next_ = (replay_next_ + 1) % replay_.size();
  }
  pending_.pop_front();
}

void DdqnLearner::update() {
  batch_.clear();
  const auto count = static_cast<std::uint32_t>(replay_.size());
  for (int b = 0; b < settings_.batch; ++b) {
    const DdqnReplayEntry& e = replay_[rng_.below(count)];
    const DdqnStateInputs& from = inputs_for(e, true);
    batch_.states.add_set(from.node_features, from.state_features);
    const DdqnStateInputs& to = inputs_for(e, false);  // may overwrite scratch_: from is added already
    batch_.next_states.add_set(to.node_features, to.state_features);
    batch_.actions.push_back(e.action_row);
    batch_.rewards.push_back(e.reward);
    batch_.discounts.push_back(e.discount);
    batch_.demonstrated.push_back(e.demonstrated ? 1 : 0);
  }
  adam_.set_learning_rate(learning_rate());
  const learn::UpdateStats stats = update_.update(online_, target_, adam_, batch_);
  ++updates_;
  // A loss that is not finite has made the network's parameters NaN or infinite: every later update and
  // every Q-value would be too, and a model saved from it would act in index order.
  if (!std::isfinite(stats.loss) || !std::isfinite(stats.margin_loss)) {
    throw std::runtime_error("the training diverged: the loss of update " + std::to_string(updates_) + " (step " +
                             std::to_string(steps_) + ") is " + (std::isnan(stats.loss + stats.margin_loss) ? "nan" : "infinite") +
                             "; no model written (a lower ddqn.learning_rate, or another --init-model)");
  }
  loss_sum_ += stats.loss;
  margin_loss_sum_ += stats.margin_loss;
  ++loss_count_;
  if (settings_.target_tau > 0.0) {
    learn::DoubleQUpdate<float>::polyak_update(target_, online_, static_cast<float>(settings_.target_tau));
  } else if (updates_ % settings_.target_period == 0) {
    learn::DoubleQUpdate<float>::hard_update(target_, online_);
  }
}

DdqnMeanLosses DdqnLearner::take_mean_losses() {
  const double none = std::numeric_limits<double>::quiet_NaN();
  const DdqnMeanLosses mean{loss_count_ == 0 ? none : loss_sum_ / static_cast<double>(loss_count_),
                            loss_count_ == 0 ? none : margin_loss_sum_ / static_cast<double>(loss_count_)};
  loss_sum_ = margin_loss_sum_ = 0.0;
  loss_count_ = 0;
  return mean;
}

}  // namespace uavsim
