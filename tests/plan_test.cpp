// Unit tests of the tour planner (uavsim_plan): the direct evaluator against a hand computation, the
// subsequence algebra and every neighbourhood's O(1) move values against the direct evaluator, and ils
// against brute force (n <= 8) and an exact dynamic programme (n = 12..14); determinism, warm starts,
// the time limit and the checks of the inputs.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "plan_instances.hpp"
#include "uavsim/plan/ils.hpp"
#include "uavsim/plan/neighbourhoods.hpp"
#include "uavsim/plan/subsequence.hpp"
#include "uavsim/plan/tour_problem.hpp"
#include "uavsim/common/stop_request.hpp"

using namespace uavsim;
using test::grid_layout_problem;
using test::random_matrix_problem;
using test::random_order;

namespace {

// Values agree to 1e-9 of their size (or of 1, near 0): far above rounding, far below any real difference.
void expect_close(double expected, double actual, const std::string& what) {
  EXPECT_NEAR(expected, actual, 1e-9 * std::max(1.0, std::abs(expected))) << what;
}

// The weights and discounts every algebra test runs under: the defaults, gamma = 1 and 0, negative weights.
struct Variant {
  RevenueWeights weights;
  double gamma;
};
const Variant kVariants[] = {
    {{30.0, 7.5, 0.1}, 0.95}, {{30.0, 7.5, 0.1}, 1.0},   {{30.0, 7.5, 0.1}, 0.0},
    {{-3.0, -2.0, 5.0}, 0.9}, {{12.0, -0.5, -0.3}, 1.0}, {{0.0, 0.0, 0.0}, 0.5},
};

std::string describe(const Variant& v, int n) {
  return "n = " + std::to_string(n) + ", w = (" + std::to_string(v.weights.w1) + ", " + std::to_string(v.weights.w2) +
         ", " + std::to_string(v.weights.w3) + "), gamma = " + std::to_string(v.gamma);
}

double brute_force_optimum(const TourProblem& problem) {
  std::vector<int> order(static_cast<std::size_t>(problem.node_count));
  std::iota(order.begin(), order.end(), 0);
  double best = -INFINITY;
  do best = std::max(best, tour_return(problem, order));
  while (std::next_permutation(order.begin(), order.end()));
  return best;
}

// Determinism of the search is tested without a clock: the time limit is the only thing that could vary.
IlsSettings untimed() {
  IlsSettings settings;
  settings.time_limit_s = 0.0;
  return settings;
}

}  // namespace

TEST(TourReturn, MatchesAHandComputationOnThreeNodes) {
  // Nodes 0, 1, 2 with sp 2, 4, 1, served in the order 1, 0, 2; default weights, gamma = 0.9.
  //   step 0: start -> node 1, t = 10 s, e = 2000 J; still waiting: nodes 0, 2, S = 2 + 1 = 3
  //           R0 = 30 * 4 - 7.5 * 10 * 3 - 0.1 * 2000 = 120 - 225 - 200 = -305
  //   step 1: node 1 -> node 0, t = 4 s, e = 800 J; still waiting: node 2, S = 1
  //           R1 = 30 * 2 - 7.5 * 4 * 1 - 0.1 * 800 = 60 - 30 - 80 = -50
  //   step 2: node 0 -> node 2, t = 6 s, e = 1200 J; nothing waits, S = 0
  //           R2 = 30 * 1 - 0 - 0.1 * 1200 = -90
  //   J = -305 + 0.9 * (-50) + 0.81 * (-90) = -305 - 45 - 72.9 = -422.9
  TourProblem problem;
  problem.node_count = 3;
  problem.priority = {2, 4, 1};
  problem.gamma = 0.9;
  problem.time_s.assign(12, 999.0);  // legs the tour does not take
  problem.energy_j.assign(12, 1e6);
  const auto set_leg = [&](int from, int to, double t, double e) {
    problem.time_s[from * 3 + to] = t;
    problem.energy_j[from * 3 + to] = e;
  };
  set_leg(0, 1, 10.0, 2000.0);  // row 0: the start
  set_leg(2, 0, 4.0, 800.0);    // row 2: node 1
  set_leg(1, 2, 6.0, 1200.0);   // row 1: node 0
  const std::vector<int> order{1, 0, 2};
  EXPECT_NEAR(tour_return(problem, order), -422.9, 1e-9);
  EXPECT_NEAR(SubsequenceAlgebra(problem).rooted(order).a, -422.9, 1e-9);
}

TEST(Subsequence, SummariesFollowTheirDefinitions) {
  Rng rng(11);
  for (const Variant& v : kVariants) {
    const TourProblem p = random_matrix_problem(rng, 9, v.weights, v.gamma);
    const SubsequenceAlgebra algebra(p);
    for (int trial = 0; trial < 20; ++trial) {
      const std::vector<int> order = random_order(rng, 9);
      const int m = 1 + static_cast<int>(rng.below(9));
      const std::span<const int> piece(order.data(), static_cast<std::size_t>(m));
      // A and B straight from their definitions in subsequence.hpp.
      double a = 0.0;
      double b = 0.0;
      double g = 1.0;
      for (int i = 0; i < m; ++i) {
        int after = 0;
        for (int k = i + 1; k < m; ++k) after += p.priority[piece[k]];
        a += g * p.weights.w1 * p.priority[piece[i]];
        if (i > 0) {
          const double t = p.leg_time_s(piece[i - 1] + 1, piece[i]);
          a -= g * (p.weights.w2 * t * after + p.weights.w3 * p.leg_energy_j(piece[i - 1] + 1, piece[i]));
          b += g * t;
        }
        g *= p.gamma;
      }
      const Subsequence s = algebra.of(piece);
      expect_close(a, s.a, "A, " + describe(v, 9));
      expect_close(p.weights.w2 * b, s.w, "W = w2 B, " + describe(v, 9));
      expect_close(s.priority_sum - p.priority[piece.front()], s.after_first, "Q, " + describe(v, 9));
      EXPECT_EQ(s.length, m);
      EXPECT_EQ(s.first, piece.front());
      EXPECT_EQ(s.last, piece.back() + 1);
    }
  }
}

TEST(Subsequence, ConcatenationOfRandomSplitsIsTheTourReturn) {
  Rng rng(12);
  for (const Variant& v : kVariants) {
    for (const int n : {1, 2, 3, 7, 30}) {
      const TourProblem p = random_matrix_problem(rng, n, v.weights, v.gamma);
      const SubsequenceAlgebra algebra(p);
      for (int trial = 0; trial < 30; ++trial) {
        const std::vector<int> order = random_order(rng, n);
        const double direct = tour_return(p, order);
        expect_close(direct, algebra.rooted(order).a, "whole tour, " + describe(v, n));
        // Three pieces (any of them may be empty), joined left to right and right to left.
        int cut1 = static_cast<int>(rng.below(static_cast<std::uint32_t>(n + 1)));
        int cut2 = static_cast<int>(rng.below(static_cast<std::uint32_t>(n + 1)));
        if (cut1 > cut2) std::swap(cut1, cut2);
        const std::span<const int> all(order);
        const Subsequence head = algebra.rooted(all.first(static_cast<std::size_t>(cut1)));
        const Subsequence middle = algebra.of(all.subspan(cut1, static_cast<std::size_t>(cut2 - cut1)));
        const Subsequence tail = algebra.of(all.subspan(cut2));
        expect_close(direct, algebra.join(algebra.join(head, middle), tail).a, "(h + m) + t, " + describe(v, n));
        expect_close(direct, algebra.join(head, algebra.join(middle, tail)).a, "h + (m + t), " + describe(v, n));
        expect_close(direct, algebra.joined_a(algebra.join(head, middle), tail), "joined_a, " + describe(v, n));
        // The middle piece reversed, as 2-opt makes it.
        std::vector<int> turned = order;
        std::reverse(turned.begin() + cut1, turned.begin() + cut2);
        const Subsequence reversed = algebra.reversed(all.subspan(cut1, static_cast<std::size_t>(cut2 - cut1)));
        expect_close(tour_return(p, turned), algebra.join(algebra.join(head, reversed), tail).a,
                     "reversed middle, " + describe(v, n));
      }
    }
  }
}

TEST(Neighbourhoods, ApplyMoveDoesWhatItsDocumentationSays) {
  const std::vector<int> start{0, 1, 2, 3, 4, 5};
  const auto moved = [&](Move move) {
    std::vector<int> order = start;
    apply_move(order, move);
    return order;
  };
  EXPECT_EQ(moved({Neighbourhood::swap, 1, 4}), (std::vector<int>{0, 4, 2, 3, 1, 5}));
  EXPECT_EQ(moved({Neighbourhood::two_opt, 1, 3}), (std::vector<int>{0, 3, 2, 1, 4, 5}));
  EXPECT_EQ(moved({Neighbourhood::reinsertion, 1, 4}), (std::vector<int>{0, 2, 3, 4, 1, 5}));
  EXPECT_EQ(moved({Neighbourhood::reinsertion, 4, 0}), (std::vector<int>{4, 0, 1, 2, 3, 5}));
  EXPECT_EQ(moved({Neighbourhood::or_opt_2, 3, 0}), (std::vector<int>{3, 4, 0, 1, 2, 5}));
  EXPECT_EQ(moved({Neighbourhood::or_opt_3, 0, 3}), (std::vector<int>{3, 4, 5, 0, 1, 2}));
  EXPECT_THROW(moved({Neighbourhood::or_opt_3, 2, 4}), std::invalid_argument);
  EXPECT_THROW(moved({Neighbourhood::swap, 3, 3}), std::invalid_argument);
}

TEST(Neighbourhoods, EveryMoveValueIsTheDirectReturnOfTheMovedTour) {
  Rng rng(13);
  for (const Variant& v : kVariants) {
    for (const int n : {1, 2, 3, 4, 5, 9, 25}) {
      const TourProblem p = random_matrix_problem(rng, n, v.weights, v.gamma);
      TourNeighbourhoods tour(p);
      for (int trial = 0; trial < 3; ++trial) {
        tour.set_order(random_order(rng, n));
        expect_close(tour_return(p, tour.order()), tour.value(), "tour, " + describe(v, n));
        for (const Neighbourhood kind : kNeighbourhoods) {
          const int length = kind == Neighbourhood::or_opt_3 ? 3 : kind == Neighbourhood::or_opt_2 ? 2 : 1;
          const long expected_moves = kind == Neighbourhood::swap || kind == Neighbourhood::two_opt
                                          ? static_cast<long>(n) * (n - 1) / 2
                                      : n >= length ? static_cast<long>(n - length + 1) * (n - length)
                                                    : 0L;
          long moves = 0;
          double best = -INFINITY;
          tour.for_each_move(kind, [&](const ValuedMove& m) {
            ++moves;
            std::vector<int> order = tour.order();
            apply_move(order, m.move);
            expect_close(tour_return(p, order), m.value,
                         std::string(neighbourhood_name(kind)) + " (" + std::to_string(m.move.i) + ", " +
                             std::to_string(m.move.j) + "), " + describe(v, n));
            best = std::max(best, m.value);
          });
          EXPECT_EQ(moves, expected_moves) << neighbourhood_name(kind) << ", n = " << n;
          const auto best_move = tour.best_move(kind);
          ASSERT_EQ(best_move.has_value(), moves > 0);
          if (best_move) {
            EXPECT_EQ(best_move->value, best);
          }
        }
        // Applying moves keeps the incremental summaries equal to the direct return.
        for (int step = 0; step < 20 && n >= 4; ++step) {
          const Neighbourhood kind = kNeighbourhoods[rng.below(kNeighbourhoods.size())];
          std::vector<ValuedMove> all;
          tour.for_each_move(kind, [&](const ValuedMove& m) { all.push_back(m); });
          if (all.empty()) continue;
          const ValuedMove chosen = all[rng.below(static_cast<std::uint32_t>(all.size()))];
          std::vector<int> expected = tour.order();
          apply_move(expected, chosen.move);
          tour.apply(chosen.move);
          EXPECT_EQ(tour.order(), expected);
          expect_close(tour_return(p, expected), tour.value(), "after apply, " + describe(v, n));
          expect_close(chosen.value, tour.value(), "predicted, " + describe(v, n));
        }
      }
    }
  }
}

TEST(Ils, FindsTheBruteForceOptimumUpToEightNodes) {
  Rng instances(21);
  for (int n = 1; n <= 8; ++n) {
    for (int trial = 0; trial < 12; ++trial) {
      // Layouts like uavsim's, random legs with the default weights, random legs with negative weights.
      const Variant& v = kVariants[trial % 3 == 1 ? 0 : 3];
      const TourProblem p =
          trial % 3 == 0 ? grid_layout_problem(instances, n) : random_matrix_problem(instances, n, v.weights, v.gamma);
      Rng rng(100 + trial);
      const IlsResult result = plan_ils(p, untimed(), rng);
      const double optimum = brute_force_optimum(p);
      expect_close(optimum, result.discounted_return,
                   "ils, n = " + std::to_string(n) + ", trial " + std::to_string(trial));
      expect_close(optimum, tour_return(p, result.order), "its tour, n = " + std::to_string(n));
      EXPECT_FALSE(result.time_limit_hit);
    }
  }
}

TEST(Ils, MatchesTheExactDynamicProgrammeOnTwelveToFourteenNodes) {
  Rng instances(22);
  for (int n = 12; n <= 14; ++n) {
    for (int trial = 0; trial < 5; ++trial) {
      const TourProblem p = trial >= 3 ? random_matrix_problem(instances, n) : grid_layout_problem(instances, n);
      const double optimum = test::exact_optimum(p);
      Rng rng(200 + trial);
      const IlsResult result = plan_ils(p, untimed(), rng);
      EXPECT_NEAR(optimum, result.discounted_return, 1e-9 * std::abs(optimum)) << "n = " << n << ", trial " << trial;
      expect_close(result.discounted_return, tour_return(p, result.order), "its tour");
    }
  }
}

TEST(Ils, TheDynamicProgrammeAgreesWithBruteForce) {
  Rng instances(23);
  for (int n = 1; n <= 7; ++n) {
    const TourProblem p = random_matrix_problem(instances, n, kVariants[n % 6].weights, kVariants[n % 6].gamma);
    expect_close(brute_force_optimum(p), test::exact_optimum(p), "n = " + std::to_string(n));
  }
}

TEST(Ils, IsDeterministicForASeedAndNeverWorseThanItsStart) {
  Rng instances(24);
  const TourProblem p = grid_layout_problem(instances, 40);
  Rng none(0);
  const double greedy = tour_return(p, construct_greedy(p, 0.0, none));
  Rng first(7);
  Rng second(7);
  const IlsResult a = plan_ils(p, untimed(), first);
  const IlsResult b = plan_ils(p, untimed(), second);
  EXPECT_EQ(a.order, b.order);
  EXPECT_EQ(a.discounted_return, b.discounted_return);
  EXPECT_EQ(a.iterations_run, b.iterations_run);
  EXPECT_EQ(a.moves_applied, b.moves_applied);
  expect_close(greedy, a.initial_return, "the first restart starts from the greedy");
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Rng rng(seed);
    const IlsResult r = plan_ils(p, untimed(), rng);
    EXPECT_GE(r.discounted_return, greedy) << "seed " << seed;
    EXPECT_GE(r.discounted_return, r.initial_return) << "seed " << seed;
    EXPECT_EQ(r.restarts_run, 7);         // ceil(250 / 40)
    EXPECT_GE(r.iterations_run, 7 * 25);  // I_ILS = min(40, 25) per restart at least
  }
  // The randomized constructions differ from the greedy, and are no better than what ils makes of them.
  Rng draws(8);
  for (int k = 0; k < 5; ++k) EXPECT_LE(tour_return(p, construct_greedy(p, 0.25, draws)), a.discounted_return);
}

TEST(Ils, AWarmStartIsNeverMadeWorse) {
  Rng instances(25);
  const TourProblem p = random_matrix_problem(instances, 30, {-3.0, -2.0, 5.0}, 0.9);
  const std::vector<int> initial = random_order(instances, 30);
  IlsSettings settings = untimed();
  settings.restarts = 1;
  settings.iterations = 5;
  Rng rng(9);
  const IlsResult r = plan_ils(p, settings, rng, initial);
  expect_close(tour_return(p, initial), r.initial_return, "the warm start's J");
  EXPECT_GE(r.discounted_return, r.initial_return);
  EXPECT_GE(r.iterations_run, 5);  // I_ILS = 5 stale iterations at least
}

// polish_tour with no ILS iterations is RVND alone: from a random tour it ends at a tour that no move of any
// neighbourhood improves (each checked here by its best move), never worse than its start; with iterations
// it is never worse than that, and the same generator state gives the same tour.
TEST(Ils, APolishEndsAtALocalOptimumNeverWorseThanItsStart) {
  Rng instances(28);
  const TourProblem p = grid_layout_problem(instances, 40);
  const std::vector<int> start = random_order(instances, 40);
  Rng rng(3);
  const IlsResult local = polish_tour(p, start, 0, 0.0, rng);
  EXPECT_EQ(local.iterations_run, 0);
  expect_close(tour_return(p, start), local.initial_return, "the start's J");
  expect_close(tour_return(p, local.order), local.discounted_return, "the polished tour's J");
  EXPECT_GT(local.discounted_return, local.initial_return);
  TourNeighbourhoods tour(p);
  tour.set_order(local.order);
  for (const Neighbourhood h : kNeighbourhoods) {
    const auto best = tour.best_move(h);
    ASSERT_TRUE(best.has_value());
    EXPECT_LE(best->value, local.discounted_return + 1e-9 * std::abs(local.discounted_return)) << neighbourhood_name(h);
  }
  Rng a(4), b(4);
  const IlsResult iterated = polish_tour(p, start, 5, 0.0, a);
  EXPECT_EQ(polish_tour(p, start, 5, 0.0, b).order, iterated.order);
  EXPECT_EQ(iterated.iterations_run, 5);
  EXPECT_GE(iterated.discounted_return, tour_return(p, start));
  EXPECT_THROW(polish_tour(p, std::vector<int>{0, 1}, 0, 0.0, a), std::invalid_argument);
}

TEST(Ils, TheTimeLimitStopsTheSearchWithAValidTour) {
  Rng instances(26);
  const TourProblem p = grid_layout_problem(instances, 1000);
  IlsSettings settings;
  settings.time_limit_s = 0.05;
  Rng rng(10);
  const IlsResult r = plan_ils(p, settings, rng);
  EXPECT_TRUE(r.time_limit_hit);
  ASSERT_EQ(r.order.size(), 1000u);
  expect_close(tour_return(p, r.order), r.discounted_return, "the tour's J");
  EXPECT_GE(r.discounted_return, r.initial_return);
  EXPECT_LT(r.elapsed_s, 5.0);  // one O(n^2) scan past the limit, on a loaded machine
}

// A stop request (SIGINT) ends the search at its first check, before any move: the plan is the first
// restart's start, the myopic greedy (construct_greedy with alpha = 0, drawn independently here), with no
// time limit at all.
TEST(Ils, AStopRequestEndsTheSearchWithTheBestTourSoFar) {
  Rng instances(27);
  const TourProblem p = grid_layout_problem(instances, 1000);
  IlsSettings settings;
  settings.time_limit_s = 0.0;
  Rng rng(11);
  Rng greedy_rng(12);
  const std::vector<int> greedy = construct_greedy(p, 0.0, greedy_rng);
  request_stop();
  const IlsResult r = plan_ils(p, settings, rng);
  clear_stop_request();
  EXPECT_TRUE(r.interrupted);
  EXPECT_FALSE(r.time_limit_hit);
  EXPECT_EQ(r.order, greedy);
  EXPECT_EQ(r.restarts_run, 1);
  EXPECT_EQ(r.moves_applied, 0);
  expect_close(tour_return(p, greedy), r.discounted_return, "the greedy tour's J");
  EXPECT_LT(r.elapsed_s, 5.0);
  // Without the request the same search runs on and improves the tour (until a short time limit).
  Rng again(11);
  settings.time_limit_s = 0.2;
  const IlsResult full = plan_ils(p, settings, again);
  EXPECT_FALSE(full.interrupted);
  EXPECT_GT(full.moves_applied, 0);
}

TEST(Ils, PlansEmptyAndOneNodeProblems) {
  TourProblem empty;
  Rng rng(1);
  const IlsResult none = plan_ils(empty, {}, rng);
  EXPECT_TRUE(none.order.empty());
  EXPECT_EQ(none.discounted_return, 0.0);
  Rng instances(27);
  const TourProblem one = grid_layout_problem(instances, 1);
  const IlsResult single = plan_ils(one, {}, rng);
  EXPECT_EQ(single.order, std::vector<int>{0});
  expect_close(tour_return(one, single.order), single.discounted_return, "n = 1");
  EXPECT_EQ(single.iterations_run, 0);
}

TEST(Ils, RejectsBadInputNamingIt) {
  Rng instances(28);
  const TourProblem good = grid_layout_problem(instances, 4);
  Rng rng(1);
  const auto message = [&](const TourProblem& p, const IlsSettings& s, std::vector<int> initial = {}) {
    try {
      plan_ils(p, s, rng, initial);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  IlsSettings settings;  // automatic: the paper's budget up to 25 nodes, less beyond
  EXPECT_EQ(settings.iterations_for(20), 20);
  EXPECT_EQ(settings.iterations_for(300), 25);
  EXPECT_EQ(settings.restarts_for(1), 10);
  EXPECT_EQ(settings.restarts_for(25), 10);
  EXPECT_EQ(settings.restarts_for(26), 10);
  EXPECT_EQ(settings.restarts_for(50), 5);
  EXPECT_EQ(settings.restarts_for(63), 4);
  EXPECT_EQ(settings.restarts_for(1000), 4);
  settings.iterations = 7;
  settings.restarts = 3;
  EXPECT_EQ(settings.iterations_for(300), 7);
  EXPECT_EQ(settings.restarts_for(300), 3);
  settings = {};
  settings.restarts = -1;
  EXPECT_NE(message(good, settings).find("ils.restarts = -1"), std::string::npos) << message(good, settings);
  settings = {};
  settings.iterations = -2;
  EXPECT_NE(message(good, settings).find("ils.iterations = -2"), std::string::npos);
  settings = {};
  settings.time_limit_s = -1.0;
  EXPECT_NE(message(good, settings).find("ils.time_limit_s = -1"), std::string::npos);
  settings = {};
  settings.alpha_max = 2.0;
  EXPECT_NE(message(good, settings).find("ils.alpha_max = 2"), std::string::npos);

  TourProblem bad = good;
  bad.priority[2] = 5;
  EXPECT_NE(message(bad, {}).find("priority[2] = 5"), std::string::npos) << message(bad, {});
  bad = good;
  bad.gamma = 1.5;
  EXPECT_NE(message(bad, {}).find("gamma = 1.5"), std::string::npos);
  bad = good;
  bad.time_s.pop_back();
  EXPECT_NE(message(bad, {}).find("time_s.size() = 19"), std::string::npos) << message(bad, {});
  bad = good;
  bad.energy_j[3] = NAN;
  EXPECT_NE(message(bad, {}).find("energy_j[3]"), std::string::npos);
  EXPECT_NE(message(good, {}, {0, 1, 1, 2}).find("order[2] = 1"), std::string::npos) << message(good, {}, {0, 1, 1, 2});
  EXPECT_NE(message(good, {}, {0, 1, 2}).find("order.size() = 3"), std::string::npos);
  EXPECT_THROW(tour_return(good, std::vector<int>{0, 1, 2, 7}), std::invalid_argument);
}
