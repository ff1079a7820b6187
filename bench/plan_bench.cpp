// ils's planning time (uavsim_plan) with its default settings on layouts like uavsim's
// (tests/plan_instances.hpp): n nodes on distinct 50 m cells of a ceil(sqrt(6 n))-cell square, priorities
// 1..4, 5 m/s, default weights, gamma 0.95. One layout per n; each iteration plans it from a fresh
// generator, so every iteration does the same work. Counters: J of the plan, the greedy nearest-neighbour
// tour's J, and whether the time limit stopped the search (1) or the iterations did (0).

#include <benchmark/benchmark.h>

#include "plan_instances.hpp"
#include "nearest_tour.hpp"
#include "uavsim/plan/ils.hpp"

namespace {

using namespace uavsim;

void BM_PlanIls(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Rng layout_rng = Rng::for_stream(1, "plan-bench-layout");
  const TourProblem problem = test::grid_layout_problem(layout_rng, n);
  IlsResult result;
  for (auto _ : state) {
    Rng rng = Rng::for_stream(1, "plan-bench");
    result = plan_ils(problem, IlsSettings{}, rng);
    benchmark::DoNotOptimize(result.order.data());
  }
  state.counters["J"] = result.discounted_return;
  state.counters["J_greedy_nn"] = tour_return(problem, bench::nearest_neighbour(problem));
  state.counters["ils_iterations"] = result.iterations_run;
  state.counters["time_limit_hit"] = result.time_limit_hit ? 1 : 0;
}
BENCHMARK(BM_PlanIls)->Arg(20)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
