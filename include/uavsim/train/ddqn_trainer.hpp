#pragma once
// The offline trainer of ddqn (`uavsim train`): episodes in the engine-free model world (the decision
// problem's own steps, no SimGrid), each on a layout drawn afresh, with a DdqnLearner learning from every
// step. Every validate_every steps it decodes greedily on a fixed validation set of layouts (its own seeds,
// never the study's) and measures the mean gap of the discounted return to a reference plan (ils, with a
// fixed iteration budget so that it is the same on any machine); the model it returns is the one with the
// lowest validation gap (an early-stopping checkpoint, as Stable-Baselines3's EvalCallback keeps), or with
// keep = last the network at the end of training. The same seed and settings give the same model, bit for
// bit, unless a time limit cuts training short.

#include <functional>
#include <memory>
#include <vector>

#include "uavsim/plan/ils.hpp"
#include "uavsim/policy/ddqn/ddqn_model.hpp"
#include "uavsim/policy/ddqn/learner.hpp"
#include "uavsim/policy/ddqn/training_plan.hpp"
#include "uavsim/policy/ils_policy.hpp"
#include "uavsim/run/training.hpp"

namespace uavsim {

/// A demonstration episode of training (DdqnLearningSettings::demonstrations): ils plans the tour (2 restarts
/// of 10 iterations, the validation's budget) and acts, and the learner stores every step as its own.
class DdqnDemonstrationPolicy final : public Policy {
 public:
  /// ils on `layout`'s decision problem, each of its steps stored into `learner` (discount `gamma`).
  DdqnDemonstrationPolicy(std::shared_ptr<const DdqnLayout> layout, DdqnLearner& learner, double gamma);
  bool learns() const override { return true; }
  void begin_episode(const EpisodeContext& context) override { ils_.begin_episode(context); }
  int choose(const State& state) override { return ils_.choose(state); }
  void learn(const Transition& t) override;
  void end_episode() override { learner_.end_episode(); }

 private:
  std::shared_ptr<const DdqnLayout> layout_;
  DdqnLearner& learner_;
  IlsPolicy ils_;
};

/// One row of the learning curve (training.csv).
struct DdqnTrainingRow {
  long step = 0;              ///< environment steps so far
  long episodes = 0;          ///< training episodes so far
  long updates = 0;           ///< network updates so far
  double epsilon = 0.0;       ///< exploration now
  double learning_rate = 0.0; ///< Adam's now
  double loss = 0.0;          ///< mean Huber loss of the updates since the last row (NaN: none)
  double margin_loss = 0.0;   ///< their mean margin loss, unweighted (0 with no margin; NaN: no update)
  double mean_return = 0.0;   ///< mean discounted return of the training episodes since the last row
  double validation_gap = 0.0;  ///< mean over the validation layouts of (J_ref - J) / |J_ref|, greedy decoding
  double wall_s = 0.0;        ///< wall-clock time so far (not reproducible)
};

/// The validation layouts and their references.
struct DdqnValidation {
  std::vector<std::shared_ptr<const DdqnLayout>> layouts;  ///< sizes min, geometric mean, max x placements x seeds
  std::vector<double> reference_return;  ///< ils's discounted return on each
  std::vector<double> greedy_return;     ///< nearest-neighbour's, for scale
  double greedy_gap = 0.0;               ///< greedy's mean gap to the reference
};

/// Trains a ddqn on generated layouts.
class DdqnTrainer {
 public:
  /// A trainer of `plan` (checked: InputError naming the setting).
  explicit DdqnTrainer(DdqnTrainingPlan plan);

  /// Trains; `monitor` is told of progress in steps (done, total) and may stop it; `on_row` gets each
  /// learning-curve row, `on_checkpoint` the validation's step, the best model so far and the current one.
  /// Returns the best model (by validation gap), its `training` fields filled in.
  DdqnModel train(TrainingMonitor* monitor, const std::function<void(const DdqnTrainingRow&)>& on_row,
                  const std::function<void(long step, const DdqnModel& best, const DdqnModel& last)>& on_checkpoint);

  /// The validation set (built by the constructor).
  const DdqnValidation& validation() const { return validation_; }
  /// The mean validation gap of `network` (greedy decoding).
  double validation_gap(nn::SetQNetwork<float>& network) const;
  /// Whether the last train() was stopped (time limit or monitor) before its steps were done.
  bool stopped_early() const { return stopped_early_; }

 private:
  DdqnModel model_of(const nn::SetQNetwork<float>& network) const;

  DdqnTrainingPlan plan_;
  DdqnValidation validation_;
  bool stopped_early_ = false;
};

/// The discounted return of `policy`'s greedy episode on `layout`, in the model world.
double greedy_episode_return(Policy& policy, const DecisionProblem& problem, double gamma);

}  // namespace uavsim
