// The scaling driver of scripts/bench --scaling: one policy on one generated n-node problem, in its own
// process so that its peak resident memory is its own. Prints one JSON object.
//
//   bench_scaling double-q N [--episodes=8000] [--dense-limit-bytes=B] [--seed=S]
//   bench_scaling optimal N [--seed=S]
//
// double-q trains under the paper's schedule (scaled to --episodes) in the model world and is evaluated;
// the exact optimum (n <= 20) gives its optimality gap. optimal builds its table (n + 1) 2^n.

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "../tests/test_support.hpp"
#include "uavsim/policy/double_q.hpp"
#include "uavsim/policy/optimal.hpp"
#include "uavsim/run/model_world.hpp"
#include "uavsim/run/training.hpp"

namespace {

using namespace uavsim;

long resident_kib() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return resident * 4;  // 4 KiB pages
}

long peak_resident_kib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

double cpu_s() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

double wall_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

long option(int argc, char** argv, const char* name, long fallback) {
  const std::size_t length = std::strlen(name);
  for (int i = 3; i < argc; ++i) {
    if (std::strncmp(argv[i], name, length) == 0 && argv[i][length] == '=') return std::stol(argv[i] + length + 1);
  }
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_scaling double-q|optimal N [--episodes=E] [--dense-limit-bytes=B] [--seed=S]\n");
    return 2;
  }
  const std::string policy = argv[1];
  const int n = std::stoi(argv[2]);
  const long seed = option(argc, argv, "--seed", 1);
  Rng layout_rng(static_cast<std::uint64_t>(seed));
  const DecisionProblem problem(test::random_grid_problem(layout_rng, n));
  const LearningParams learning;
  const long rss_before_kib = resident_kib();

  if (policy == "optimal") {
    const double start_wall = wall_s();
    const double start_cpu = cpu_s();
    OptimalPolicy optimal(problem, learning.gamma);
    const double value = optimal.value(problem.initial_state());
    const double build_cpu_s = cpu_s() - start_cpu;
    const double build_wall_s = wall_s() - start_wall;
    const double table_bytes = static_cast<double>(n + 1) * static_cast<double>(std::uint64_t{1} << n) *
                               (sizeof(double) + sizeof(std::uint8_t));
    std::printf(
        "{\"policy\": \"optimal\", \"nodes\": %d, \"seed\": %ld, \"build_cpu_s\": %.6f, \"build_wall_s\": %.6f, "
        "\"table_bytes\": %.0f, \"rss_before_kib\": %ld, \"peak_rss_kib\": %ld, \"value\": %.17g}\n",
        n, seed, build_cpu_s, build_wall_s, table_bytes, rss_before_kib, peak_resident_kib(), value);
    return 0;
  }
  if (policy != "double-q") {
    std::fprintf(stderr, "bench_scaling: unknown policy '%s'\n", policy.c_str());
    return 2;
  }
  const int episodes = static_cast<int>(option(argc, argv, "--episodes", 8000));
  const auto dense_limit = static_cast<std::size_t>(option(argc, argv, "--dense-limit-bytes",
                                                           static_cast<long>(QTable::kDefaultDenseLimitBytes)));
  Rng rng = Rng::for_stream(static_cast<std::uint64_t>(seed), "double-q");
  const TrainingSchedule schedule{episodes, {episodes / 8, episodes * 4 / 5}};  // the paper's 1000 / 6400 of 8000

  const double start_wall = wall_s();
  const double start_cpu = cpu_s();
  DoubleQPolicy double_q(problem, learning, DoubleQPolicy::Selector::random, rng, dense_limit);
  ModelWorld world(problem);
  PolicyRecord record;
  train_and_evaluate(problem, learning.gamma, schedule, double_q, world, record);
  const double run_cpu_s = cpu_s() - start_cpu;
  const double run_wall_s = wall_s() - start_wall;
  const long peak_kib = peak_resident_kib();
  const long rss_after_kib = resident_kib();
  const QTable& table = double_q.table();

  // The optimality gap of the evaluation round (after the measurements: the optimum has its own table).
  double optimum = 0.0;
  if (n <= 20) optimum = OptimalPolicy(problem, learning.gamma).value(problem.initial_state());
  std::printf(
      "{\"policy\": \"double-q\", \"nodes\": %d, \"seed\": %ld, \"episodes\": %d, \"decisions\": %llu, "
      "\"table\": \"%s\", \"train_wall_s\": %.6f, \"run_cpu_s\": %.6f, \"run_wall_s\": %.6f, "
      "\"stored_states\": %zu, \"table_bytes\": %zu, \"rss_before_kib\": %ld, \"rss_after_kib\": %ld, "
      "\"peak_rss_kib\": %ld, \"discounted_return\": %.17g, \"optimum\": %.17g}\n",
      n, seed, episodes, static_cast<unsigned long long>(record.training_decisions), table.dense() ? "dense" : "hashed",
      record.training_wall_s, run_cpu_s, run_wall_s, table.stored_states(), table.memory_bytes(), rss_before_kib,
      rss_after_kib, peak_kib, record.evaluation.totals.discounted_return, optimum);
  return 0;
}
