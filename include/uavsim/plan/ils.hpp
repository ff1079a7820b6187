#pragma once
// ils: iterated local search for the tour problem (uavsim/plan/tour_problem.hpp), after GILS-RVND (Silva,
// Subramanian, Vidal, Ochi, "A simple and effective metaheuristic for the Minimum Latency Problem", EJOR
// 221, 2012): I_max restarts, each a randomized greedy construction improved by RVND local search (swap,
// 2-opt, reinsertion, Or-opt-2, Or-opt-3 in random order, best improvement, the list restarted on each
// improvement), then perturbed (two random segments exchanged: a double bridge) and improved again until
// I_ILS iterations in a row bring nothing better. The best tour of all restarts is kept. Moves are valued
// in O(1) by concatenating subsequences (uavsim/plan/subsequence.hpp).

#include <span>
#include <vector>

#include "uavsim/common/rng.hpp"
#include "uavsim/plan/tour_problem.hpp"

namespace uavsim {

/// The settings of plan_ils; defaults here and nowhere else.
struct IlsSettings {
  /// I_ILS: ILS iterations in a row without improvement before a restart, >= 0; 0: automatic, min(n, 25).
  /// The paper's min(n, 100) is the same up to 25 nodes; at n = 100 it makes a plan take seconds.
  int iterations = 0;
  /// I_max: the restarts (each one construction and its ILS), >= 0; 0: automatic, ceil(250 / n) clamped to
  /// 4..10: the paper's 10 up to 25 nodes, 4 from 63 on (bench/README-plan.md has the measurements).
  int restarts = 0;
  /// Wall-clock cap on the whole search, s, >= 0; 0: none. When it stops the search, the result is the best
  /// tour found so far and IlsResult::time_limit_hit is set; only then does the result depend on the clock.
  /// The default leaves the automatic budget's plans of n = 100 room on cores shared with other work
  /// (bench_plan measures their time; bench/README-plan.md).
  double time_limit_s = 2.0;
  /// The construction picks uniformly among the ceil(alpha |CL|) best candidates, alpha drawn uniformly in
  /// [0, alpha_max] at each restart (the paper's R = {0, 0.01, ..., 0.25}); in [0, 1].
  double alpha_max = 0.25;

  /// I_ILS for a problem of `node_count` nodes: `iterations`, or min(n, 25) if that is 0.
  int iterations_for(int node_count) const;
  /// I_max for a problem of `node_count` nodes: `restarts`, or ceil(250 / n) clamped to 4..10 if that is 0.
  int restarts_for(int node_count) const;
};

/// Throws std::invalid_argument naming the setting ("ils.restarts"), its value and the allowed range.
void check_ils_settings(const IlsSettings& settings);

/// What plan_ils found.
struct IlsResult {
  std::vector<int> order;          ///< the best tour: local node indices in the order of service
  double discounted_return = 0.0;  ///< its J (by concatenation; equal to tour_return's up to rounding)
  double initial_return = 0.0;     ///< J of the first restart's starting tour: the warm start, or the greedy
  int iterations_run = 0;          ///< ILS iterations (perturbation and local search), all restarts together
  int restarts_run = 0;            ///< restarts begun (fewer than I_max only when the time limit stopped it)
  int moves_applied = 0;           ///< improving moves applied by the local searches
  bool time_limit_hit = false;     ///< whether the time limit stopped the search
  bool interrupted = false;        ///< whether a stop request (SIGINT, stop_request.hpp) stopped it: the best so far
  double elapsed_s = 0.0;          ///< wall-clock time of the search (informative only)
};

/// The randomized greedy construction: from the start, repeatedly serve one of the ceil(alpha |CL|) waiting
/// nodes (at least one) with the highest immediate revenue R of eq. 5, drawn uniformly from `rng` (ties of R
/// go to the lower index). alpha = 0 is the deterministic myopic greedy and draws nothing. O(n^2).
std::vector<int> construct_greedy(const TourProblem& problem, double alpha, Rng& rng);

/// The best tour that the ILS finds for `problem` (checked with check_tour_problem), every random draw from
/// `rng`: the same problem, settings and generator state give the same tour, unless the time limit stops the
/// search. `initial_order`, when not empty, is a permutation of 0..n-1 (checked) that the first restart
/// starts from instead of its construction (a warm start: replanning with the previous plan); the result is
/// never worse than it. Without one, the first restart starts from the myopic greedy (alpha = 0), so that
/// the result is never worse than that either. n = 0 gives an empty tour with J = 0.
IlsResult plan_ils(const TourProblem& problem, const IlsSettings& settings, Rng& rng,
                   std::span<const int> initial_order = {});

/// One restart of plan_ils from `order` (a permutation of 0..n-1, checked, as `problem` is): RVND local search,
/// then `iterations` (>= 0; 0: the local search alone) perturbations of the best tour so far, each followed
/// by RVND (a fixed budget, not plan_ils's count of iterations without improvement), stopped sooner only by
/// `time_limit_s` (0: none) or a stop request. A tour's polish for a planner that built it
/// (ddqn's search): the result is never worse than `order`, and with no time limit depends only on the
/// problem, the order and the generator's state.
IlsResult polish_tour(const TourProblem& problem, std::span<const int> order, int iterations, double time_limit_s,
                      Rng& rng);

}  // namespace uavsim
