// Training in the simulation ([training] engine = simulation, the default): the cost of a decision in
// uavsim's SimGrid actors, to compare with bench_simgrid_floor (SimGrid's own activities for one decision).
// One SimGrid engine per process: this binary holds one Simulation and runs it again at each iteration.

#include <benchmark/benchmark.h>

#include <fstream>
#include <memory>

#include "allocation_counter.hpp"
#include "uavsim/scenario/scenario_reader.hpp"
#include "uavsim/sim/simulation.hpp"

namespace {

using namespace uavsim;

constexpr int kEpisodes = 2000;

// The paper's scenario 1, double-q, trained in the simulation for kEpisodes episodes (the paper's
// schedule scaled to that length), then evaluated.
void BM_TrainSimulation(benchmark::State& state) {
  std::ifstream file(UAVSIM_SOURCE_DIR "/scenarios/paper-scenario1.ini");
  static const Scenario scenario =
      read_scenario(file, "paper-scenario1.ini",
                    {"policy=double-q", "training.episodes=" + std::to_string(kEpisodes),
                     "training.epsilon_hold=" + std::to_string(kEpisodes / 8),
                     "training.epsilon_zero=" + std::to_string(kEpisodes * 4 / 5)});
  static Simulation simulation(scenario, {});
  std::uint64_t decisions = 0;
  const bench::AllocationCount before = bench::allocations();
  for (auto _ : state) {
    const Recorder recorder = simulation.run();
    decisions = recorder.policies().front().training_decisions + recorder.policies().front().evaluation.totals.decisions;
  }
  const bench::AllocationCount after = bench::allocations();
  const double all_decisions = static_cast<double>(decisions) * static_cast<double>(state.iterations());
  state.counters["decisions_per_s"] = benchmark::Counter(static_cast<double>(decisions), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["time_per_decision"] = benchmark::Counter(
      static_cast<double>(decisions), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["allocs_per_decision"] = static_cast<double>(after.count - before.count) / all_decisions;
}
BENCHMARK(BM_TrainSimulation)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
