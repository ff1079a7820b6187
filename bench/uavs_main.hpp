#pragma once
// main() of the benchmarks that fly K UAVs (fleet_bench.cpp, baselines/fleet_floor.cpp): --uavs=K, then
// Google Benchmark's own options.

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <cstring>
#include <vector>

namespace uavsim::bench {

/// Sets `uavs` from --uavs=K and runs the registered benchmarks with every other argument.
inline int run_benchmarks_with_uavs_option(int argc, char** argv, int& uavs) {
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--uavs=", 7) == 0) {
      uavs = std::atoi(argv[i] + 7);
    } else {
      rest.push_back(argv[i]);
    }
  }
  int rest_argc = static_cast<int>(rest.size());
  benchmark::Initialize(&rest_argc, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace uavsim::bench
