#include "uavsim/run/training.hpp"

#include <chrono>
#include <limits>

#include "uavsim/run/episode.hpp"
#include "uavsim/run/model_world.hpp"

namespace uavsim {

namespace {

// The training episodes, for any world or for the model world (whose EpisodeRunner::run overload inlines
// the visits): one loop, compiled for both.
template <class AnyWorld>
void train_in(const EpisodeRunner& runner, const DecisionProblem& problem, const TrainingSchedule& schedule,
              Policy& policy, AnyWorld& world, PolicyRecord& record, TrainingMonitor* monitor) {
  EpisodeResult result;
  result.order.reserve(problem.node_count());
  const int episodes = policy.learns() ? schedule.episodes : 0;
  record.reserve_training(episodes, problem.node_count());
  const auto wall_start = std::chrono::steady_clock::now();
  for (int episode = 1; episode <= episodes; ++episode) {
    const EpisodeContext context{episode, schedule.epsilon.at(episode), true};
    runner.run(policy, world, context, false, result);
    if (result.cut_short) {  // stopped during the episode: what it did is not recorded
      record.interrupted = true;
      break;
    }
    record.add_training_episode(episode, 0, context.epsilon, result.totals, result.order);
    if (monitor != nullptr) {
      monitor->on_episode(record.policy, episode, episodes);
      if (monitor->stop_requested()) {
        record.interrupted = true;
        break;
      }
    }
  }
  record.training_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
}

}  // namespace

void train(const DecisionProblem& problem, double gamma, const TrainingSchedule& schedule, Policy& policy, World& world,
           PolicyRecord& record, TrainingMonitor* monitor) {
  const EpisodeRunner runner(problem, gamma);
  auto* model = dynamic_cast<ModelWorld*>(&world);
  record.training_engine = model != nullptr ? TrainingEngine::model : TrainingEngine::simulation;
  if (model != nullptr) {
    train_in(runner, problem, schedule, policy, *model, record, monitor);
  } else {
    train_in(runner, problem, schedule, policy, world, record, monitor);
  }
}

void train_and_evaluate(const DecisionProblem& problem, double gamma, const TrainingSchedule& schedule, Policy& policy,
                        World& training_world, World& evaluation_world, PolicyRecord& record,
                        TrainingMonitor* monitor) {
  train(problem, gamma, schedule, policy, training_world, record, monitor);
  if (record.interrupted) return;
  const EpisodeRunner runner(problem, gamma);

  EpisodeResult result;
  runner.run(policy, evaluation_world, EpisodeContext{0, 0.0, false}, true, result);
  if (result.cut_short) {  // stopped during the evaluation (a plan, say): no evaluation
    record.interrupted = true;
    return;
  }
  Evaluation& evaluation = record.evaluation;
  evaluation.totals = result.totals;
  evaluation.order = result.order;
  evaluation.legs = result.legs;
  evaluation.service_delay_s.assign(problem.node_count(), std::numeric_limits<double>::quiet_NaN());
  record_service_delays(result.legs, evaluation.service_delay_s);
  if (problem.config().channel.random()) {
    // What the model expected of the tour flown, for the predicted-against-realised gap (summary.json).
    ModelWorld expected(problem);
    expected.use_expected_channel();
    expected.reset();
    State state = problem.initial_state(), next;
    double revenue = 0.0, discounted = 0.0, discount = 1.0;
    for (int node : result.order) {
      if (!DecisionProblem::is_waiting(state, node)) continue;  // collected in range on the way (not with this channel)
      const StepResult step = take_step(problem, expected, state, node, next);
      revenue += step.revenue;
      discounted += discount * step.revenue;
      discount *= gamma;
      swap(state, next);  // uavsim::swap(State&, State&)
    }
    evaluation.predicted_revenue = revenue;
    evaluation.predicted_discounted_return = discounted;
  }
}

void record_service_delays(const std::vector<LegRecord>& legs, std::vector<double>& delay_s) {
  for (const LegRecord& leg : legs) {
    if (leg.failure == ServiceFailure::none) delay_s[leg.node] = leg.target_end_s;
    for (const RangeCollection& c : leg.range) {
      if (c.collected) delay_s[c.node] = leg.arrive_s + c.end_s;
    }
  }
}

void train_and_evaluate(const DecisionProblem& problem, double gamma, const TrainingSchedule& schedule, Policy& policy,
                        World& world, PolicyRecord& record, TrainingMonitor* monitor) {
  train_and_evaluate(problem, gamma, schedule, policy, world, world, record, monitor);
}

}  // namespace uavsim
