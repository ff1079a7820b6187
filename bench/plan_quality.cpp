// ils's quality on layouts like uavsim's (tests/plan_instances.hpp), with its default settings or those
// given by --restarts, --iterations, --time-limit-s:
//   - the gap to the exact optimum (a dynamic programme over (location, waiting set), 168 MB at n = 20),
//     gap = (J* - J_ils) / |J*|, over `--layouts` random layouts of `--exact-n` nodes (and greedy NN's);
//   - the gain over greedy nearest-neighbour (always fly to the nearest waiting node), (J_ils - J_nn) / |J_nn|,
//     over the same number of layouts of each of `--greedy-n` nodes;
//   - with --reference-restarts=R, also the gap to a longer search on those layouts: ils with R restarts,
//     I_ILS = 100, no time limit; the better of it and the plan is the reference;
//   - with --sweep, instead: how often ils misses the exact optimum on 150 random problems of each n in
//     2..8 (brute force) and 20 of each n in 12..15 (the DP): layouts, random legs, random legs with
//     negative weights.
// Prints markdown tables (bench/README-plan.md). Usage: bench_plan_quality [--layouts=20] [--exact-n=20]
// [--greedy-n=50,100] [--reference-restarts=0] [--restarts=R] [--iterations=I] [--time-limit-s=T] [--sweep]
// [--seed=1]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "plan_instances.hpp"
#include "nearest_tour.hpp"
#include "uavsim/plan/ils.hpp"

namespace {

using namespace uavsim;

struct Summary {
  double mean = 0.0;
  double min = INFINITY;
  double max = -INFINITY;
  void add(double x, int count) {
    mean += x / count;
    min = std::min(min, x);
    max = std::max(max, x);
  }
};

std::vector<int> parse_list(const char* text) {
  std::vector<int> out;
  for (const char* p = text; *p;) {
    out.push_back(std::atoi(p));
    while (*p && *p != ',') ++p;
    if (*p == ',') ++p;
  }
  return out;
}

// plan_ils, and the CPU time it took (std::clock: the process's, which is this thread's here), beside its
// wall-clock elapsed_s: on shared cores, the difference is the time spent waiting for one.
IlsResult timed_plan(const TourProblem& p, const IlsSettings& settings, Rng& rng, double& cpu_s) {
  const std::clock_t before = std::clock();
  IlsResult r = plan_ils(p, settings, rng);
  cpu_s = static_cast<double>(std::clock() - before) / CLOCKS_PER_SEC;
  return r;
}

double brute_force_optimum(const TourProblem& p) {
  std::vector<int> order(static_cast<std::size_t>(p.node_count));
  std::iota(order.begin(), order.end(), 0);
  double best = -INFINITY;
  do best = std::max(best, tour_return(p, order));
  while (std::next_permutation(order.begin(), order.end()));
  return best;
}

void sweep(const IlsSettings& settings, std::uint64_t seed) {
  std::printf("| n | problems | exact optimum by | ils missed it | worst gap |\n|---|---|---|---|---|\n");
  const auto row = [&](int first_n, int last_n, int per_n, const char* exact_by) {
    Rng instances = Rng::for_stream(seed, "plan-quality-sweep-" + std::to_string(first_n));
    int missed = 0;
    double worst = 0.0;
    for (int n = first_n; n <= last_n; ++n) {
      for (int k = 0; k < per_n; ++k) {
        const TourProblem p = k % 3 == 0   ? test::grid_layout_problem(instances, n)
                              : k % 3 == 1 ? test::random_matrix_problem(instances, n)
                                           : test::random_matrix_problem(instances, n, {-3.0, -2.0, 5.0}, 0.9);
        Rng rng = Rng::for_stream(seed + k, "plan-quality-ils");
        const IlsResult r = plan_ils(p, settings, rng);
        const double optimum = n <= 8 ? brute_force_optimum(p) : test::exact_optimum(p);
        const double gap = (optimum - r.discounted_return) / std::max(1.0, std::abs(optimum));
        if (gap > 1e-9) ++missed;
        worst = std::max(worst, gap);
      }
    }
    std::printf("| %d..%d | %d | %s | %d | %.4f%% |\n", first_n, last_n, (last_n - first_n + 1) * per_n, exact_by,
                missed, 100.0 * worst);
  };
  row(2, 8, 150, "brute force");
  row(12, 15, 20, "DP");
}

}  // namespace

int main(int argc, char** argv) {
  int layouts = 20;
  int exact_n = 20;
  std::vector<int> greedy_n{50, 100};
  std::uint64_t seed = 1;
  int reference_restarts = 0;
  bool run_sweep = false;
  IlsSettings settings;  // the defaults, unless overridden
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--layouts=", 10) == 0)
      layouts = std::atoi(argv[i] + 10);
    else if (std::strncmp(argv[i], "--exact-n=", 10) == 0)
      exact_n = std::atoi(argv[i] + 10);
    else if (std::strncmp(argv[i], "--greedy-n=", 11) == 0)
      greedy_n = parse_list(argv[i] + 11);
    else if (std::strncmp(argv[i], "--seed=", 7) == 0)
      seed = std::strtoull(argv[i] + 7, nullptr, 10);
    else if (std::strncmp(argv[i], "--reference-restarts=", 21) == 0)
      reference_restarts = std::atoi(argv[i] + 21);
    else if (std::strncmp(argv[i], "--restarts=", 11) == 0)
      settings.restarts = std::atoi(argv[i] + 11);
    else if (std::strncmp(argv[i], "--iterations=", 13) == 0)
      settings.iterations = std::atoi(argv[i] + 13);
    else if (std::strncmp(argv[i], "--time-limit-s=", 15) == 0)
      settings.time_limit_s = std::atof(argv[i] + 15);
    else if (std::strcmp(argv[i], "--sweep") == 0)
      run_sweep = true;
    else {
      std::fprintf(stderr,
                   "usage: %s [--layouts=20] [--exact-n=20] [--greedy-n=50,100] [--reference-restarts=0] [--restarts=R]"
                   " [--iterations=I] [--time-limit-s=T] [--sweep] [--seed=1]\n",
                   argv[0]);
      return 2;
    }
  }
  try {
    check_ils_settings(settings);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  if (layouts < 1 || exact_n < 0 || exact_n > 24 || reference_restarts < 0) {
    std::fprintf(stderr,
                 "--layouts must be >= 1, --exact-n in 0..24 (0: no exact comparison), --reference-restarts >= 0\n");
    return 2;
  }
  std::printf("ils: restarts %d, iterations %d (0: automatic), time limit %g s; seed %llu\n\n", settings.restarts,
              settings.iterations, settings.time_limit_s, static_cast<unsigned long long>(seed));
  if (run_sweep) {
    sweep(settings, seed);
    return 0;
  }

  if (exact_n > 0) {
    Rng layout_rng = Rng::for_stream(seed, "plan-quality-exact");
    Summary gap;
    Summary greedy_gap;
    Summary plan_s;
    Summary cpu_s;
    int optimal = 0;
    int limited = 0;
    for (int k = 0; k < layouts; ++k) {
      const TourProblem p = test::grid_layout_problem(layout_rng, exact_n);
      const double optimum = test::exact_optimum(p);
      Rng rng = Rng::for_stream(seed + k, "plan-quality-ils");
      double cpu = 0.0;
      const IlsResult r = timed_plan(p, settings, rng, cpu);
      cpu_s.add(cpu, layouts);
      // ils and the DP sum in different orders: a plan "above" the optimum by rounding is at the optimum.
      const double g = std::max(0.0, (optimum - r.discounted_return) / std::abs(optimum));
      gap.add(100.0 * g, layouts);
      greedy_gap.add(100.0 * (optimum - tour_return(p, bench::nearest_neighbour(p))) / std::abs(optimum), layouts);
      plan_s.add(r.elapsed_s, layouts);
      optimal += g <= 1e-9 ? 1 : 0;
      limited += r.time_limit_hit ? 1 : 0;
      std::fprintf(stderr, "n = %d layout %d: J* = %.6f, ils %.6f, gap %.3g%%\n", exact_n, k, optimum,
                   r.discounted_return, 100.0 * g);
    }
    std::printf(
        "| n | layouts | ils: mean gap to optimum | max gap | optimum found (1e-9) | time limit hit |"
        " plan time: mean wall | max wall | mean CPU | greedy NN: mean gap |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
    std::printf("| %d | %d | %.4f%% | %.4f%% | %d of %d | %d | %.1f ms | %.1f ms | %.1f ms | %.2f%% |\n\n", exact_n,
                layouts, gap.mean, gap.max, optimal, layouts, limited, 1e3 * plan_s.mean, 1e3 * plan_s.max,
                1e3 * cpu_s.mean, greedy_gap.mean);
  }

  if (!greedy_n.empty()) {
    std::printf(
        "| n | layouts | mean gain over greedy NN | min gain | max gain | ils better | time limit hit |"
        " plan time: mean wall | max wall | mean CPU |");
    if (reference_restarts > 0)
      std::printf(" mean gap to %d restarts | max gap | their mean CPU |", reference_restarts);
    std::printf("\n|---|---|---|---|---|---|---|---|---|---|%s\n", reference_restarts > 0 ? "---|---|---|" : "");
  }
  for (const int n : greedy_n) {
    Rng layout_rng = Rng::for_stream(seed, "plan-quality-greedy-" + std::to_string(n));
    Summary gain;
    Summary plan_s;
    Summary cpu_s;
    Summary reference_gap;
    Summary reference_s;
    int better = 0;
    int limited = 0;
    for (int k = 0; k < layouts; ++k) {
      const TourProblem p = test::grid_layout_problem(layout_rng, n);
      const double greedy = tour_return(p, bench::nearest_neighbour(p));
      Rng rng = Rng::for_stream(seed + k, "plan-quality-ils");
      double cpu = 0.0;
      const IlsResult r = timed_plan(p, settings, rng, cpu);
      cpu_s.add(cpu, layouts);
      const double g = (r.discounted_return - greedy) / std::abs(greedy);
      gain.add(100.0 * g, layouts);
      plan_s.add(r.elapsed_s, layouts);
      better += r.discounted_return > greedy ? 1 : 0;
      limited += r.time_limit_hit ? 1 : 0;
      if (reference_restarts > 0) {
        IlsSettings longer;
        longer.restarts = reference_restarts;
        longer.iterations = 100;
        longer.time_limit_s = 0.0;
        Rng reference_rng = Rng::for_stream(seed + k, "plan-quality-reference");
        double reference_cpu = 0.0;
        const IlsResult best = timed_plan(p, longer, reference_rng, reference_cpu);
        const double reference = std::max(best.discounted_return, r.discounted_return);
        reference_gap.add(100.0 * (reference - r.discounted_return) / std::abs(reference), layouts);
        reference_s.add(reference_cpu, layouts);
      }
    }
    std::printf("| %d | %d | %.2f%% | %.2f%% | %.2f%% | %d of %d | %d | %.1f ms | %.1f ms | %.1f ms |", n, layouts,
                gain.mean, gain.min, gain.max, better, layouts, limited, 1e3 * plan_s.mean, 1e3 * plan_s.max,
                1e3 * cpu_s.mean);
    if (reference_restarts > 0) {
      std::printf(" %.4f%% | %.4f%% | %.0f ms |", reference_gap.mean, reference_gap.max, 1e3 * reference_s.mean);
    }
    std::printf("\n");
  }
  return 0;
}
