// ils, after GILS-RVND (Silva, Subramanian, Vidal, Ochi, EJOR 221, 2012, Algorithms 1-3), for the
// discounted return of eq. 5 (uavsim/plan/tour_problem.hpp):
//
//   J(pi) = sum_k gamma^k R_k,   R_k = w1 sp_{v_k} - w2 t(u_k, v_k) S_{k+1} - w3 e(u_k, v_k).
//
//   for r = 1 .. I_max:
//     s = construction (at r = 1: the warm start if any, else the myopic greedy, alpha = 0); s = RVND(s)
//     s* = s; repeat  s = RVND(perturb(s*)); s* = max(s*, s)  until I_ILS iterations in a row leave s* as it was
//     keep the best s* of all restarts
//
// The construction ranks the waiting nodes by the immediate revenue R of serving them next (the paper ranks
// by distance, which knows nothing of priorities or of the weights' signs). Where the paper's pseudocode
// would loop on equal values, a move is taken only when it improves J by more than a relative 1e-12 and the
// rebuilt J (an exact function of the tour) is then higher: J rises strictly, so the search always ends.

#include "uavsim/plan/ils.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "uavsim/plan/neighbourhoods.hpp"
#include "uavsim/common/stop_request.hpp"
#include "uavsim/common/text.hpp"

namespace uavsim {

namespace {

using Clock = std::chrono::steady_clock;

[[noreturn]] void bad_setting(const std::string& key, const std::string& value, const std::string& problem) {
  throw std::invalid_argument(key + " = " + value + ": " + problem);
}

// Rounding in the O(1) values is far below this; a smaller gain is not worth a move.
bool improves(double candidate, double current) { return candidate > current + 1e-12 * std::abs(current); }

class Deadline {
 public:
  Deadline(Clock::time_point start, double limit_s)
      : enabled_(limit_s > 0.0),
        at_(start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(limit_s))) {}
  bool passed() const { return enabled_ && Clock::now() >= at_; }
  /// Whether the search must stop: the time limit passed, or a stop was requested (SIGINT).
  bool stop() const { return stop_requested() || passed(); }

 private:
  bool enabled_;
  Clock::time_point at_;
};

Move inverse(const Move& move) {
  if (move.neighbourhood == Neighbourhood::swap || move.neighbourhood == Neighbourhood::two_opt) return move;
  return Move{move.neighbourhood, move.j, move.i};
}

class Search {
 public:
  Search(const TourProblem& problem, Rng& rng, Deadline deadline) : tour_(problem), rng_(rng), deadline_(deadline) {}

  TourNeighbourhoods& tour() { return tour_; }
  bool stopped() const { return stopped_; }
  int moves_applied() const { return moves_applied_; }

  // RVND: a random neighbourhood's best move while it improves; the full list again after each one.
  void local_search() {
    std::array<Neighbourhood, kNeighbourhoods.size()> list = kNeighbourhoods;
    auto count = static_cast<std::uint32_t>(list.size());
    while (count > 0) {
      if (deadline_.stop()) {
        stopped_ = true;
        return;
      }
      const std::uint32_t k = rng_.below(count);
      const auto best = tour_.best_move(list[k]);
      if (best && improves(best->value, tour_.value())) {
        const double before = tour_.value();
        tour_.apply(best->move);
        if (tour_.value() > before) {
          ++moves_applied_;
          list = kNeighbourhoods;
          count = static_cast<std::uint32_t>(list.size());
          continue;
        }
        tour_.apply(inverse(best->move));  // the O(1) value was rounding: the rebuilt J did not rise
      }
      list[k] = list[count - 1];
      --count;
    }
  }

  // The double bridge of GILS-RVND: two disjoint segments of 1..ceil(n/10) nodes exchange places.
  std::vector<int> perturb(const std::vector<int>& order) {
    const int n = static_cast<int>(order.size());
    const int longest = std::max(1, (n + 9) / 10);
    const int length1 = 1 + static_cast<int>(rng_.below(static_cast<std::uint32_t>(longest)));
    const int length2 = 1 + static_cast<int>(rng_.below(static_cast<std::uint32_t>(longest)));
    const int start1 = static_cast<int>(rng_.below(static_cast<std::uint32_t>(n - length1 - length2 + 1)));
    const int start2 =
        start1 + length1 + static_cast<int>(rng_.below(static_cast<std::uint32_t>(n - length2 - start1 - length1 + 1)));
    std::vector<int> out;
    out.reserve(order.size());
    const auto piece = [&](int from, int to) { out.insert(out.end(), order.begin() + from, order.begin() + to); };
    piece(0, start1);
    piece(start2, start2 + length2);
    piece(start1 + length1, start2);
    piece(start1, start1 + length1);
    piece(start2 + length2, n);
    return out;
  }

 private:
  TourNeighbourhoods tour_;
  Rng& rng_;
  Deadline deadline_;
  bool stopped_ = false;
  int moves_applied_ = 0;
};

}  // namespace

// The automatic budget: the paper's (I_ILS = min(n, 100), I_max = 10) up to 25 nodes, where a plan takes
// milliseconds; beyond, I_ILS = 25 and fewer restarts, which bench_plan_quality found within 0.004% on average
// of 10 restarts with I_ILS = 100 at n = 50 and 100, for a sixth of their CPU time (bench/README-plan.md).
int IlsSettings::iterations_for(int node_count) const { return iterations > 0 ? iterations : std::min(node_count, 25); }

int IlsSettings::restarts_for(int node_count) const {
  if (restarts > 0) return restarts;
  return node_count <= 25 ? 10 : std::clamp((250 + node_count - 1) / node_count, 4, 10);
}

void check_ils_settings(const IlsSettings& settings) {
  if (settings.iterations < 0)
    bad_setting("ils.iterations", std::to_string(settings.iterations), "must be >= 0 (0: min(n, 25))");
  if (settings.restarts < 0) {
    bad_setting("ils.restarts", std::to_string(settings.restarts), "must be >= 0 (0: ceil(250 / n) clamped to 4..10)");
  }
  if (!(settings.time_limit_s >= 0.0) || !std::isfinite(settings.time_limit_s)) {
    bad_setting("ils.time_limit_s", shortest_text(settings.time_limit_s), "must be finite and >= 0 (0: no limit)");
  }
  if (!(settings.alpha_max >= 0.0 && settings.alpha_max <= 1.0)) {
    bad_setting("ils.alpha_max", shortest_text(settings.alpha_max), "must be in [0, 1]");
  }
}

namespace {

// construct_greedy without its checks (O(n^2) themselves), for plan_ils's restarts.
std::vector<int> greedy_order(const TourProblem& problem, double alpha, Rng& rng) {
  const int n = problem.node_count;
  const RevenueWeights& w = problem.weights;
  std::vector<int> waiting(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) waiting[i] = i;
  int waiting_priority_sum = 0;
  for (const int sp : problem.priority) waiting_priority_sum += sp;

  struct Candidate {
    double revenue;
    int node;
  };
  // A total order (ties to the lower index), so that the r-th best is one node whatever the library.
  const auto better = [](const Candidate& x, const Candidate& y) {
    return x.revenue > y.revenue || (x.revenue == y.revenue && x.node < y.node);
  };
  std::vector<Candidate> candidates;
  std::vector<int> order;
  order.reserve(static_cast<std::size_t>(n));
  int from = 0;
  while (!waiting.empty()) {
    candidates.clear();
    for (const int node : waiting) {
      const int sp = problem.priority[node];
      candidates.push_back(
          {revenue(w, sp, waiting_priority_sum - sp, problem.leg_time_s(from, node), problem.leg_energy_j(from, node)),
           node});
    }
    const auto restricted =
        std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(alpha * static_cast<double>(candidates.size()))));
    std::size_t pick = 0;
    if (restricted == 1) {
      pick =
          static_cast<std::size_t>(std::min_element(candidates.begin(), candidates.end(), better) - candidates.begin());
    } else {
      pick = rng.below(static_cast<std::uint32_t>(restricted));
      std::nth_element(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(pick), candidates.end(),
                       better);
    }
    const int node = candidates[pick].node;
    order.push_back(node);
    waiting_priority_sum -= problem.priority[node];
    waiting.erase(std::find(waiting.begin(), waiting.end(), node));
    from = node + 1;
  }
  return order;
}

// One restart's search from the tour set in `search`: RVND, then perturbation and RVND until `iterations` in a
// row leave the restart's best as it was, or `most` iterations in all; the restart's best replaces result's if
// it is better.
void iterate(Search& search, int iterations, IlsResult& result, int most = std::numeric_limits<int>::max()) {
  TourNeighbourhoods& tour = search.tour();
  const int n = static_cast<int>(tour.order().size());
  search.local_search();
  std::vector<int> restart_best = tour.order();
  double restart_best_return = tour.value();
  // One node has one tour, and no perturbation: nothing to iterate.
  for (int stale = 0, run = 0; n >= 2 && stale < iterations && run < most && !search.stopped(); ++run) {
    tour.set_order(search.perturb(restart_best));
    search.local_search();
    ++result.iterations_run;
    if (improves(tour.value(), restart_best_return)) {
      restart_best = tour.order();
      restart_best_return = tour.value();
      stale = 0;
    } else {
      ++stale;
    }
  }
  if (restart_best_return > result.discounted_return) {
    result.order = std::move(restart_best);
    result.discounted_return = restart_best_return;
  }
}

}  // namespace

std::vector<int> construct_greedy(const TourProblem& problem, double alpha, Rng& rng) {
  check_tour_problem(problem);
  if (!(alpha >= 0.0 && alpha <= 1.0)) bad_setting("construct_greedy alpha", shortest_text(alpha), "must be in [0, 1]");
  return greedy_order(problem, alpha, rng);
}

IlsResult plan_ils(const TourProblem& problem, const IlsSettings& settings, Rng& rng,
                   std::span<const int> initial_order) {
  check_tour_problem(problem);
  check_ils_settings(settings);
  if (!initial_order.empty()) check_tour_order(problem, initial_order);
  const Clock::time_point start = Clock::now();
  IlsResult result;
  const int n = problem.node_count;
  if (n == 0) return result;

  Search search(problem, rng, Deadline(start, settings.time_limit_s));
  TourNeighbourhoods& tour = search.tour();
  const int iterations = settings.iterations_for(n);
  const int restarts = settings.restarts_for(n);
  result.discounted_return = -std::numeric_limits<double>::infinity();
  for (int restart = 0; restart < restarts; ++restart) {
    ++result.restarts_run;
    if (restart == 0 && !initial_order.empty()) {
      tour.set_order(initial_order);
    } else {
      const double alpha = restart == 0 ? 0.0 : settings.alpha_max * rng.uniform01();
      tour.set_order(greedy_order(problem, alpha, rng));
    }
    if (restart == 0) result.initial_return = tour.value();
    iterate(search, iterations, result);
    if (search.stopped()) break;
  }
  result.moves_applied = search.moves_applied();
  result.interrupted = search.stopped() && stop_requested();
  result.time_limit_hit = search.stopped() && !result.interrupted;
  result.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

IlsResult polish_tour(const TourProblem& problem, std::span<const int> order, int iterations, double time_limit_s,
                      Rng& rng) {
  check_tour_problem(problem);
  check_tour_order(problem, order);
  if (iterations < 0) bad_setting("polish_tour iterations", std::to_string(iterations), "must be >= 0");
  const Clock::time_point start = Clock::now();
  IlsResult result;
  if (problem.node_count == 0) return result;
  Search search(problem, rng, Deadline(start, time_limit_s));
  search.tour().set_order(order);
  result.restarts_run = 1;
  result.initial_return = search.tour().value();
  result.discounted_return = -std::numeric_limits<double>::infinity();
  // A budget of iterations in all, not of stale ones: far from its local optima (a large tour) every
  // perturbation improves, and a count of stale iterations would not end for a long while.
  iterate(search, iterations, result, iterations);
  result.moves_applied = search.moves_applied();
  result.interrupted = search.stopped() && stop_requested();
  result.time_limit_hit = search.stopped() && !result.interrupted;
  result.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace uavsim
