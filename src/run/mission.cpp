#include "uavsim/run/mission.hpp"

#include "uavsim/run/rounds.hpp"
#include "uavsim/run/training.hpp"

namespace uavsim {

std::vector<PolicyRun> make_policy_runs(const RunSettings& settings, const DecisionProblem& problem, Recorder& recorder) {
  std::vector<PolicyRun> runs;
  for (const std::string& name : settings.policies) {
    const PolicyInfo& info = PolicyRegistry::global().at(name);
    const std::string section = PolicyRegistry::section_of(name);
    auto options = settings.policy_options.find(section);
    const PolicyOptions empty(section, {});
    PolicyRun run;
    run.rng = std::make_unique<Rng>(Rng::for_stream(settings.seed, name));
    run.policy = info.make(PolicyContext{problem, settings.learning,
                                         options == settings.policy_options.end() ? empty : options->second, *run.rng});
    run.record = &recorder.begin_policy(name);
    runs.push_back(std::move(run));
  }
  return runs;
}

std::vector<PolicyRun> make_fleet_policy_runs(const RunSettings& settings, const DecisionProblem& problem, int uav) {
  std::vector<PolicyRun> runs;
  for (const std::string& name : settings.policies) {
    const PolicyInfo& info = PolicyRegistry::global().at(name);
    const std::string section = PolicyRegistry::section_of(name);
    auto options = settings.policy_options.find(section);
    const PolicyOptions empty(section, {});
    PolicyRun run;
    run.rng = std::make_unique<Rng>(Rng::for_stream(settings.seed, uav == 0 ? name : name + "@uav-" + std::to_string(uav + 1)));
    run.policy = info.make(PolicyContext{problem, settings.learning,
                                         options == settings.policy_options.end() ? empty : options->second, *run.rng});
    runs.push_back(std::move(run));
  }
  return runs;
}

void run_policies(const RunSettings& settings, const DecisionProblem& problem, std::vector<PolicyRun>& runs,
                  World& training_world, World& evaluation_world, TrainingMonitor* monitor) {
  bool stopped = false;
  for (PolicyRun& run : runs) {
    // Once stopped, the runs that follow never start: they are interrupted too, with nothing recorded.
    stopped = stopped || (monitor != nullptr && monitor->stop_requested());
    if (stopped) {
      run.record->interrupted = true;
      continue;
    }
    training_world.restart_channel_draws();
    evaluation_world.restart_channel_draws();
    if (settings.mission.mode == MissionSettings::Mode::rounds) {
      // Training (offline, episodes from the initial state), then the mission's rounds in the simulation.
      train(problem, settings.learning.gamma, settings.schedule, *run.policy, training_world,
            *run.record, monitor);
      if (!run.record->interrupted) run_rounds(settings, problem, *run.policy, evaluation_world, *run.record, monitor);
    } else {
      train_and_evaluate(problem, settings.learning.gamma, settings.schedule, *run.policy,
                         training_world, evaluation_world, *run.record, monitor);
      // With the shared medium, summary.json shows every node at the end of the evaluation (the data
      // collected in range is accounted there); one UAV's outputs without it stay as they were.
      if (problem.shares_medium() && !run.record->interrupted) {
        run.record->nodes_at_end.clear();
        for (int i = 0; i < problem.node_count(); ++i) run.record->nodes_at_end.push_back(evaluation_world.read_node(i));
      }
    }
    run.record->info = run.policy->info();
    stopped = run.record->interrupted;
  }
}

void run_policies(const RunSettings& settings, const DecisionProblem& problem, std::vector<PolicyRun>& runs, World& world,
                  TrainingMonitor* monitor) {
  run_policies(settings, problem, runs, world, world, monitor);
}

}  // namespace uavsim
