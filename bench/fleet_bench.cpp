// A fleet training in the simulation: the cost of a decision in uavsim's SimGrid actors with K UAVs over one
// claim board, to compare with bench_fleet_floor (SimGrid's own activities for the same decisions and the
// same meetings between episodes). K = 1 is the single UAV's path, unchanged (one Uav, no barrier).
// One SimGrid engine per process: `bench_fleet --uavs=K [benchmark flags]`, one process per K.
//
// The layout: 24 nodes on the cell centres of a 6 x 4 grid of 50 m cells (priorities 1..4 in turn), every
// UAV at (0, 0), double-q trained kEpisodes episodes (the paper's schedule scaled to that length).

#include <benchmark/benchmark.h>

#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "uavs_main.hpp"
#include "uavsim/scenario/scenario_reader.hpp"
#include "uavsim/sim/simulation.hpp"

namespace {

using namespace uavsim;

constexpr int kEpisodes = 400;
int g_uavs = 1;

std::string layout() {
  std::ostringstream text;
  text << "policy = double-q\n[nodes]\n";
  for (int i = 0; i < 24; ++i) text << "node = " << 25 + 50 * (i % 6) << " " << 25 + 50 * (i / 6) << " " << 1 + i % 4 << "\n";
  return text.str();
}

void BM_FleetTrainSimulation(benchmark::State& state) {
  std::istringstream in(layout());
  static const Scenario scenario =
      read_scenario(in, "fleet-bench.ini",
                    {"fleet.uavs=" + std::to_string(g_uavs), "training.episodes=" + std::to_string(kEpisodes),
                     "training.epsilon_hold=" + std::to_string(kEpisodes / 8),
                     "training.epsilon_zero=" + std::to_string(kEpisodes * 4 / 5)});
  static Simulation simulation(scenario, {});
  std::uint64_t decisions = 0;
  const bench::AllocationCount before = bench::allocations();
  for (auto _ : state) {
    const Recorder recorder = simulation.run();
    const PolicyRecord& record = recorder.policies().front();
    decisions = record.training_decisions + record.evaluation.totals.decisions;
  }
  const bench::AllocationCount after = bench::allocations();
  const double all_decisions = static_cast<double>(decisions) * static_cast<double>(state.iterations());
  state.counters["uavs"] = g_uavs;
  state.counters["decisions_per_s"] = benchmark::Counter(static_cast<double>(decisions), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["time_per_decision"] = benchmark::Counter(
      static_cast<double>(decisions), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["allocs_per_decision"] = static_cast<double>(after.count - before.count) / all_decisions;
}
BENCHMARK(BM_FleetTrainSimulation)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) { return bench::run_benchmarks_with_uavs_option(argc, argv, g_uavs); }
