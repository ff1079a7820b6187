// The engine-free model: offline training ([training] engine = model) against the floor of a dense,
// allocation-free loop of the same algorithm (baselines/dense_double_q.hpp), what building a policy and
// touching fresh memory cost, and the exact optimum.

#include <benchmark/benchmark.h>
#include <sys/mman.h>

#include <fstream>

#include "allocation_counter.hpp"
#include "baselines/dense_double_q.hpp"
#include "uavsim/policy/optimal.hpp"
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
  state.counters["time_per_decision"] = benchmark::Counter(
      decisions_per_iteration, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// engine = model: the paper's scenario 1, double-q, the paper's schedule (8000 episodes), from a new
// policy at each iteration: the training loop and the evaluation round (run_policies). Building the
// policy is outside the timing (BM_BuildPolicy).
void BM_TrainModel(benchmark::State& state) {
  const Scenario scenario = paper_scenario_1();
  const DecisionProblem problem(problem_config(scenario));
  std::uint64_t decisions = 0;
  std::uint64_t allocations = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Recorder recorder;
    const RunSettings settings = run_settings(scenario);
    auto runs = make_policy_runs(settings, problem, recorder);
    ModelWorld world(problem);
    const auto before = bench::allocations();
    state.ResumeTiming();
    run_policies(settings, problem, runs, world);
    state.PauseTiming();
    allocations += bench::allocations().count - before.count;
    decisions = runs[0].record->training_decisions;
    runs.clear();
    state.ResumeTiming();
  }
  set_decision_counters(state, static_cast<double>(decisions));
  state.counters["allocs_per_decision"] =
      static_cast<double>(allocations) / (static_cast<double>(decisions) * static_cast<double>(state.iterations()));
}
BENCHMARK(BM_TrainModel)->Unit(benchmark::kMillisecond);

// The floor: the same algorithm, the same generator, as one dense loop (its tables cleared outside the
// timing). It must learn uavsim's tour, or the two did not time the same work.
void BM_DenseFloor(benchmark::State& state) {
  const Scenario scenario = paper_scenario_1();
  const DecisionProblem problem(problem_config(scenario));
  const TrainingSchedule& schedule = scenario.training.schedule;
  bench::DenseDoubleQ floor(problem, scenario.training.learning.alpha, scenario.training.learning.gamma);
  for (auto _ : state) {
    state.PauseTiming();
    floor.clear();
    Rng rng = Rng::for_stream(scenario.seed, "double-q");
    state.ResumeTiming();
    benchmark::DoNotOptimize(floor.train(schedule.episodes, schedule.epsilon, rng));
  }
  Recorder recorder;
  const RunSettings settings = run_settings(scenario);
  auto runs = make_policy_runs(settings, problem, recorder);
  ModelWorld world(problem);
  run_policies(settings, problem, runs, world);
  if (floor.greedy_order() != runs[0].record->evaluation.order) state.SkipWithError("the floor learned another tour");
  set_decision_counters(state, static_cast<double>(schedule.episodes) * problem.node_count());
}
BENCHMARK(BM_DenseFloor)->Unit(benchmark::kMillisecond);

// What a run pays once per policy: building double-q (its Q-table) from the registry.
void BM_BuildPolicy(benchmark::State& state) {
  const Scenario scenario = paper_scenario_1();
  const DecisionProblem problem(problem_config(scenario));
  const RunSettings settings = run_settings(scenario);
  for (auto _ : state) {
    Recorder recorder;
    benchmark::DoNotOptimize(make_policy_runs(settings, problem, recorder));
  }
}
BENCHMARK(BM_BuildPolicy)->Unit(benchmark::kMicrosecond);

// The machine: the first touch of a fresh 4 KiB page of anonymous memory (mmap, write one byte, munmap),
// per page. It sets what a process pays for the memory it uses for the first time.
void BM_FirstTouch(benchmark::State& state) {
  constexpr std::size_t kPages = 256;
  constexpr std::size_t kPage = 4096;
  for (auto _ : state) {
    void* p = ::mmap(nullptr, kPages * kPage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) {
      state.SkipWithError("mmap failed");
      break;
    }
    auto* bytes = static_cast<volatile char*>(p);
    for (std::size_t i = 0; i < kPages; ++i) bytes[i * kPage] = 1;
    ::munmap(p, kPages * kPage);
  }
  state.counters["time_per_page"] = benchmark::Counter(static_cast<double>(kPages),
                                                       benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_FirstTouch)->Unit(benchmark::kMicrosecond);

// The exact optimum's table on scenario 1 (rebuilt at each iteration: a fresh policy each time).
void BM_OptimalPaperScenario(benchmark::State& state) {
  const Scenario scenario = paper_scenario_1();
  const DecisionProblem problem(problem_config(scenario));
  for (auto _ : state) {
    OptimalPolicy optimal(problem, scenario.training.learning.gamma);
    benchmark::DoNotOptimize(optimal.value(problem.initial_state()));
  }
}
BENCHMARK(BM_OptimalPaperScenario)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
