// The dense C++ loop of offline double-q training (baselines/dense_double_q.hpp) on a scenario, timed as
// uavsim times its own training (summary.json's training.wall_s): scripts/bench --offline runs it side by
// side with `uavsim --training.engine=model` on the same scenario and keys.
//
//   bench_offline_floor SCENARIO.ini [key=value ...]
//
// Prints one JSON line: {"decisions": D, "wall_s": T, "order": [...]}, the order 1-based as summary.json's,
// so that the script can check that the floor learned uavsim's tour (or the two did not time the same work).

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "baselines/dense_double_q.hpp"
#include "uavsim/scenario/scenario_reader.hpp"

int main(int argc, char** argv) {
  using namespace uavsim;
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_offline_floor SCENARIO.ini [key=value ...]\n");
    return 2;
  }
  try {
    std::ifstream file(argv[1]);
    const std::vector<std::string> overrides(argv + 2, argv + argc);
    const Scenario scenario = read_scenario(file, argv[1], overrides);
    const DecisionProblem problem(problem_config(scenario));
    const TrainingSchedule& schedule = scenario.training.schedule;
    bench::DenseDoubleQ floor(problem, scenario.training.learning.alpha, scenario.training.learning.gamma);
    Rng rng = Rng::for_stream(scenario.seed, "double-q");
    const auto start = std::chrono::steady_clock::now();
    const double total = floor.train(schedule.episodes, schedule.epsilon, rng);
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::string order;
    for (int node : floor.greedy_order()) order += (order.empty() ? "" : ", ") + std::to_string(node + 1);
    std::printf("{\"decisions\": %lld, \"wall_s\": %.9g, \"order\": [%s], \"revenue_sum\": %.17g}\n",
                static_cast<long long>(schedule.episodes) * problem.node_count(), wall_s, order.c_str(), total);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_offline_floor: %s\n", e.what());
    return 2;
  }
}
