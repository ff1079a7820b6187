// Offline training on the engine-free model (what [training] engine = model runs), against the floor: a
// dense, allocation-free loop of the same algorithm (baselines/dense_double_q.hpp).

#include <benchmark/benchmark.h>

#include <fstream>

#include "baselines/dense_double_q.hpp"
#include "uavsim/run/mission.hpp"
#include "uavsim/run/model_world.hpp"
#include "uavsim/scenario/scenario_reader.hpp"

namespace {

using namespace uavsim;

Scenario paper_scenario_1() {
  std::ifstream file(UAVSIM_SOURCE_DIR "/scenarios/paper-scenario1.ini");
  return read_scenario(file, "paper-scenario1.ini", {"policy=double-q"});
}

void set_decision_counters(benchmark::State& state, double decisions_per_iteration) {
  state.counters["decisions_per_s"] = benchmark::Counter(decisions_per_iteration, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["ns_per_decision"] = benchmark::Counter(
      decisions_per_iteration * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// engine = model: the paper's scenario 1, double-q, the paper's schedule (8000 episodes): the training
// loop (run_policies; building the policy is outside the timing, see BM_BuildDoubleQ).
void BM_TrainModel(benchmark::State& state) {
  const Scenario scenario = paper_scenario_1();
  const DecisionProblem problem(problem_config(scenario, radio_service_times_s(scenario)));
  std::uint64_t decisions = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Recorder recorder;
    auto runs = make_policy_runs(scenario, problem, recorder);
    ModelWorld world(problem);
    state.ResumeTiming();
    run_policies(scenario, problem, runs, world);
    decisions = runs[0].record->training_decisions;
    state.PauseTiming();
    runs.clear();
    state.ResumeTiming();
  }
  set_decision_counters(state, static_cast<double>(decisions));
}
BENCHMARK(BM_TrainModel)->Unit(benchmark::kMillisecond);

// The floor: the same algorithm, the same generator, as one dense loop.
void BM_DenseFloor(benchmark::State& state) {
  const Scenario scenario = paper_scenario_1();
  const DecisionProblem problem(problem_config(scenario, radio_service_times_s(scenario)));
  const TrainingSchedule& schedule = scenario.training.schedule;
  bench::DenseDoubleQ floor(problem, scenario.training.learning.alpha, scenario.training.learning.gamma);
  for (auto _ : state) {
    state.PauseTiming();
    floor.clear();
    Rng rng = Rng::for_stream(scenario.seed, "double-q");
    state.ResumeTiming();
    benchmark::DoNotOptimize(floor.train(schedule.episodes, schedule.epsilon, rng));
  }
  // Same draws, same tables: the floor's tour must be uavsim's.
  Recorder recorder;
  auto runs = make_policy_runs(scenario, problem, recorder);
  ModelWorld world(problem);
  run_policies(scenario, problem, runs, world);
  if (floor.greedy_order() != runs[0].record->evaluation.order) state.SkipWithError("the floor learned another tour");
  set_decision_counters(state, static_cast<double>(schedule.episodes) * problem.node_count());
}
BENCHMARK(BM_DenseFloor)->Unit(benchmark::kMillisecond);

}  // namespace


namespace {
void BM_TrainModelWarm(benchmark::State& state) {
  using namespace uavsim;
  const Scenario scenario = paper_scenario_1();
  const DecisionProblem problem(problem_config(scenario, radio_service_times_s(scenario)));
  Recorder recorder;
  auto runs = make_policy_runs(scenario, problem, recorder);
  ModelWorld world(problem);
  std::uint64_t decisions = 0;
  for (auto _ : state) {
    state.PauseTiming();
    runs[0].record->episodes.clear();runs[0].record->orders.clear();
    state.ResumeTiming();
    run_policies(scenario, problem, runs, world);
    decisions = 48000;
  }
  set_decision_counters(state, static_cast<double>(decisions));
}
BENCHMARK(BM_TrainModelWarm)->Unit(benchmark::kMillisecond);
}
BENCHMARK_MAIN();
