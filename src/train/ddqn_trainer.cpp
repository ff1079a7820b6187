#include "uavsim/train/ddqn_trainer.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "uavsim/common/errors.hpp"
#include "uavsim/common/text.hpp"
#include "uavsim/policy/ddqn/ddqn_policy.hpp"
#include "uavsim/policy/greedy.hpp"
#include "uavsim/policy/ils_policy.hpp"
#include "uavsim/run/episode.hpp"
#include "uavsim/run/model_world.hpp"

namespace uavsim {

namespace {

/// A fixed budget (no time limit) so that the reference is the same on every machine.
IlsSettings reference_settings() {
  IlsSettings s;
  s.restarts = 2;
  s.iterations = 10;
  s.time_limit_s = 0.0;
  return s;
}

int log_uniform_nodes(Rng& rng, int min_nodes, int max_nodes) {
  const double u = rng.uniform01();
  const double n = std::exp(std::log(min_nodes) + u * (std::log(max_nodes + 1.0) - std::log(min_nodes)));
  return std::clamp(static_cast<int>(n), min_nodes, max_nodes);
}

double gap(double reference, double achieved) { return (reference - achieved) / std::abs(reference); }

/// A 64-bit seed from two 32-bit draws, the high half first. Two draws in one expression (`(a() << 32) |
/// b()`) would leave their order to the compiler, and with it the layouts and the model.
std::uint64_t draw_seed(Rng& rng) {
  const std::uint64_t high = rng.below(0xffffffffu);
  return (high << 32) | rng.below(0xffffffffu);
}

}  // namespace

double greedy_episode_return(Policy& policy, const DecisionProblem& problem, double gamma) {
  ModelWorld world(problem);
  EpisodeRunner runner(problem, gamma);
  runner.ignore_stop_requests();  // a validation's value is a result, also in the one after SIGINT
  EpisodeResult result;
  runner.run(policy, world, EpisodeContext{0, 0.0, false}, false, result);
  return result.totals.discounted_return;
}

DdqnDemonstrationPolicy::DdqnDemonstrationPolicy(std::shared_ptr<const DdqnLayout> layout, DdqnLearner& learner,
                                                 double gamma)
    : layout_(std::move(layout)), learner_(learner), ils_(layout_->problem, gamma, reference_settings(), learner.rng()) {}

void DdqnDemonstrationPolicy::learn(const Transition& t) { learner_.observe(layout_, t.from, t.action, t.revenue, t.to, true); }

DdqnTrainer::DdqnTrainer(DdqnTrainingPlan plan) : plan_(std::move(plan)) {
  if (plan_.min_nodes < 1 || plan_.max_nodes < plan_.min_nodes) {
    throw InputError("--nodes=" + std::to_string(plan_.min_nodes) + "-" + std::to_string(plan_.max_nodes) +
                     ": must be MIN-MAX with 1 <= MIN <= MAX");
  }
  if (plan_.validate_every < 1) throw SettingError("ddqn.validate_every", std::to_string(plan_.validate_every), "must be >= 1");
  if (!plan_.layout) throw InputError("ddqn training needs a layout generator");

  // Validation layouts: seeds of their own (far from the training draws), three sizes, both placements.
  const int middle = static_cast<int>(std::lround(std::sqrt(static_cast<double>(plan_.min_nodes) * plan_.max_nodes)));
  std::vector<int> sizes{plan_.min_nodes};
  if (middle > sizes.back()) sizes.push_back(middle);
  if (plan_.max_nodes > sizes.back()) sizes.push_back(plan_.max_nodes);
  std::vector<bool> placements;
  if (plan_.placement != Placement::uniform) placements.push_back(true);
  if (plan_.placement != Placement::cells) placements.push_back(false);
  const double gamma = plan_.learning.gamma;
  double greedy_gap_sum = 0.0;
  for (int nodes : sizes) {
    for (bool on_cells : placements) {
      for (int s = 0; s < plan_.validation_seeds; ++s) {
        const std::uint64_t seed = 0x5eed0000ull + 1000ull * nodes + 10ull * s + (on_cells ? 0 : 5);
        auto layout = std::make_shared<const DdqnLayout>(plan_.layout(nodes, seed, on_cells), plan_.learning.gamma);
        Rng rng(seed);
        IlsPolicy ils(layout->problem, gamma, reference_settings(), rng);
        GreedyPolicy greedy(layout->problem);
        const double reference = greedy_episode_return(ils, layout->problem, gamma);
        const double greedy_return = greedy_episode_return(greedy, layout->problem, gamma);
        validation_.layouts.push_back(layout);
        validation_.reference_return.push_back(std::max(reference, greedy_return));
        validation_.greedy_return.push_back(greedy_return);
        greedy_gap_sum += gap(validation_.reference_return.back(), greedy_return);
      }
    }
  }
  validation_.greedy_gap = greedy_gap_sum / static_cast<double>(validation_.layouts.size());
}

double DdqnTrainer::validation_gap(nn::SetQNetwork<float>& network) const {
  double sum = 0.0;
  for (std::size_t i = 0; i < validation_.layouts.size(); ++i) {
    const DecisionProblem& problem = validation_.layouts[i]->problem;
    Rng unused(0);  // greedy decoding draws nothing
    DdqnPolicy policy(problem, std::make_unique<nn::SetQNetwork<float>>(network), unused, plan_.learning.gamma);
    sum += gap(validation_.reference_return[i], greedy_episode_return(policy, problem, plan_.learning.gamma));
  }
  return sum / static_cast<double>(validation_.layouts.size());
}

DdqnModel DdqnTrainer::model_of(const nn::SetQNetwork<float>& network) const {
  DdqnModel model;
  model.network = network.config();
  model.parameters.assign(network.parameters().begin(), network.parameters().end());
  model.settings = ddqn_settings_of(validation_.layouts.front()->problem, plan_.learning.gamma);
  const DdqnLearningSettings& l = plan_.learning;
  model.training = {
      {"nodes", std::to_string(plan_.min_nodes) + "-" + std::to_string(plan_.max_nodes)},
      {"placement", plan_.placement == Placement::cells     ? "cells"
                    : plan_.placement == Placement::uniform ? "uniform"
                                                                  : "mixed"},
      {"seed", std::to_string(plan_.seed)},
      // What two keys say together; the keys recorded alone come from [ddqn]'s declarations below.
      {"margin", shortest_text(l.margin) + " (weight " + shortest_text(l.margin_weight) + ")"},
      {"learning_rate", shortest_text(l.learning_rate) + " -> " + shortest_text(l.final_learning_rate)},
      {"epsilon", shortest_text(l.epsilon_start) + " -> " + shortest_text(l.epsilon_end) + " over " +
                      shortest_text(l.epsilon_fraction) + " of the steps"},
      {"target", l.target_tau > 0.0 ? "polyak " + shortest_text(l.target_tau) : "hard every " + std::to_string(l.target_period)},
      {"validation_reference", "ils, 2 restarts of 10 iterations, no time limit"},
      {"validation_greedy_gap", shortest_text(validation_.greedy_gap)}};
  record_ddqn_plan(plan_, model.training);
  model.training.insert(plan_.training_notes.begin(), plan_.training_notes.end());
  return model;
}

DdqnModel DdqnTrainer::train(
    TrainingMonitor* monitor, const std::function<void(const DdqnTrainingRow&)>& on_row,
    const std::function<void(long step, const DdqnModel& best, const DdqnModel& last)>& on_checkpoint) {
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed_s = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  Rng rng = Rng::for_stream(plan_.seed, "ddqn-train");
  Rng layouts = Rng::for_stream(plan_.seed, "ddqn-layouts");
  Rng demonstrations = Rng::for_stream(plan_.seed, "ddqn-demonstrations");
  DdqnLearner learner(plan_.learning, rng);
  if (!plan_.initial_parameters.empty()) learner.start_from(plan_.initial_parameters);
  const long total = plan_.learning.steps;

  std::vector<float> best_parameters(learner.online().parameters().begin(), learner.online().parameters().end());
  double best_gap = std::numeric_limits<double>::infinity();
  long best_step = 0;
  double last_gap = std::numeric_limits<double>::quiet_NaN();
  long episodes = 0;
  double return_sum = 0.0;
  long return_count = 0;
  long next_validation = plan_.validate_every;
  EpisodeResult result;
  stopped_early_ = false;

  auto validate = [&] {
    DdqnTrainingRow row;
    row.step = learner.steps();
    row.episodes = episodes;
    row.updates = learner.updates();
    row.epsilon = learner.epsilon();
    row.learning_rate = learner.learning_rate();
    const DdqnMeanLosses losses = learner.take_mean_losses();
    row.loss = losses.td;
    row.margin_loss = losses.margin;
    row.mean_return = return_count == 0 ? std::numeric_limits<double>::quiet_NaN() : return_sum / return_count;
    row.validation_gap = validation_gap(learner.online());
    row.wall_s = elapsed_s();
    last_gap = row.validation_gap;
    return_sum = 0.0;
    return_count = 0;
    if (row.validation_gap < best_gap) {
      best_gap = row.validation_gap;
      best_step = row.step;
      best_parameters.assign(learner.online().parameters().begin(), learner.online().parameters().end());
    }
    if (on_row) on_row(row);
    if (on_checkpoint) {
      nn::SetQNetwork<float> best(learner.online().config());
      best.set_parameters(best_parameters);
      on_checkpoint(row.step, model_of(best), model_of(learner.online()));
    }
  };

  while (learner.steps() < total) {
    const int nodes = log_uniform_nodes(layouts, plan_.min_nodes, plan_.max_nodes);
    const bool on_cells = plan_.placement == Placement::cells ||
                          (plan_.placement == Placement::mixed && layouts.coin());
    const std::uint64_t seed = draw_seed(layouts);
    auto layout = std::make_shared<const DdqnLayout>(plan_.layout(nodes, seed, on_cells), plan_.learning.gamma);
    DdqnPolicy network_policy(layout, learner);
    const bool demonstration = plan_.learning.demonstrations > 0.0 && demonstrations.uniform01() < plan_.learning.demonstrations;
    std::optional<DdqnDemonstrationPolicy> demonstration_policy;
    if (demonstration) demonstration_policy.emplace(layout, learner, plan_.learning.gamma);
    Policy& policy = demonstration ? static_cast<Policy&>(*demonstration_policy) : network_policy;
    ModelWorld world(layout->problem);
    const EpisodeRunner runner(layout->problem, plan_.learning.gamma);
    runner.run(policy, world,
               EpisodeContext{static_cast<int>(episodes + 1), learner.epsilon(), true, plan_.learning.max_episode_steps},
               false, result);
    ++episodes;
    if (!demonstration) {  // the learning curve's return is the network's own
      return_sum += result.totals.discounted_return;
      ++return_count;
    }
    if (learner.steps() >= next_validation || learner.steps() >= total) {
      validate();
      next_validation += plan_.validate_every;
    }
    if (monitor != nullptr) monitor->on_episode("ddqn", static_cast<int>(std::min(learner.steps(), total)), static_cast<int>(total));
    if ((monitor != nullptr && monitor->stop_requested()) || (plan_.time_limit_s > 0.0 && elapsed_s() >= plan_.time_limit_s)) {
      stopped_early_ = learner.steps() < total;
      break;
    }
  }
  if (stopped_early_ || best_step == 0) validate();  // the last steps count too

  nn::SetQNetwork<float> best(learner.online().config());
  best.set_parameters(best_parameters);
  const bool keep_last = plan_.keep == DdqnKeep::last;
  DdqnModel model = model_of(keep_last ? learner.online() : best);
  model.training["kept"] = keep_last ? "last" : "best";
  model.training["steps_done"] = std::to_string(learner.steps());
  model.training["episodes"] = std::to_string(episodes);
  model.training["updates"] = std::to_string(learner.updates());
  model.training["best_step"] = std::to_string(best_step);
  model.training["validation_gap"] = shortest_text(keep_last ? last_gap : best_gap);
  model.training["stopped_early"] = stopped_early_ ? "true" : "false";
  return model;
}

}  // namespace uavsim
