// ils as a policy: its tours against the exact optimum, replanning after a failed visit, planning each
// round, and its options. Engine-free (the model world).

#include <gtest/gtest.h>

#include <algorithm>

#include "test_support.hpp"
#include "uavsim/common/errors.hpp"
#include "uavsim/policy/greedy.hpp"
#include "uavsim/policy/ils_policy.hpp"
#include "uavsim/policy/optimal.hpp"
#include "uavsim/policy/registry.hpp"
#include "uavsim/run/claim_board.hpp"
#include "uavsim/run/model_world.hpp"
#include "uavsim/run/training.hpp"

using namespace uavsim;

namespace {

Evaluation evaluate(Policy& policy, const DecisionProblem& problem, const FaultPlan* faults = nullptr) {
  ModelWorld world(problem, faults);
  PolicyRecord record;
  train_and_evaluate(problem, 0.95, TrainingSchedule{0, {}}, policy, world, record);
  return record.evaluation;
}

}  // namespace

// On random 12-node grids of the paper's density, ils's tour earns what the exact optimum earns.
TEST(IlsPolicy, ReachesTheExactOptimumOnTwelveNodes) {
  Rng layouts(11);
  for (int i = 0; i < 8; ++i) {
    const DecisionProblem p(test::random_grid_problem(layouts, 12, 9));
    OptimalPolicy optimal(p, 0.95);
    const double optimum = optimal.value(p.initial_state());
    Rng rng(i);
    IlsPolicy ils(p, 0.95, IlsSettings{}, rng);
    const Evaluation e = evaluate(ils, p);
    EXPECT_NEAR(e.totals.discounted_return, optimum, 1e-9 * std::abs(optimum)) << "layout " << i;
    EXPECT_NEAR(ils.planned_return(), optimum, 1e-9 * std::abs(optimum)) << "layout " << i;
  }
}

// At 60 nodes it beats greedy, and the return it planned is the return the world measured (with a battery
// that never needs a swap: plans know nothing of the detours home).
TEST(IlsPolicy, BeatsGreedyAndEarnsWhatItPlanned) {
  Rng layouts(5);
  DecisionProblem::Config config = test::random_grid_problem(layouts, 60, 19);
  config.uav_battery.capacity_j = 1e12;
  const DecisionProblem p(config);
  GreedyPolicy greedy(p);
  Rng rng(1);
  IlsPolicy ils(p, 0.95, IlsSettings{}, rng);
  const Evaluation planned = evaluate(ils, p);
  EXPECT_GT(planned.totals.discounted_return, evaluate(greedy, p).totals.discounted_return);
  EXPECT_NEAR(planned.totals.discounted_return, ils.planned_return(), 1e-9 * std::abs(ils.planned_return()));
  Rng again(1);
  IlsPolicy same(p, 0.95, IlsSettings{}, again);
  EXPECT_EQ(evaluate(same, p).order, planned.order);  // the same seed, the same tour
}

// A node that is silent when the UAV arrives fails its visit: ils plans again from there, and the rest of
// the episode follows that second plan.
TEST(IlsPolicy, ReplansAfterAFailedVisit) {
  Rng layouts(3);
  DecisionProblem::Config config = test::random_grid_problem(layouts, 8);
  config.hover_timeout_s = 5.0;
  const DecisionProblem p(config);
  Rng rng(2);
  IlsPolicy ils(p, 0.95, IlsSettings{}, rng);
  const Evaluation clean = evaluate(ils, p);
  const int second = clean.order[1];
  FaultPlan faults;
  faults.add({FaultKind::silent, second, 0.0});
  Rng rng2(2);
  IlsPolicy replanning(p, 0.95, IlsSettings{}, rng2);
  const Evaluation faulty = evaluate(replanning, p, &faults);
  ASSERT_EQ(faulty.order.size(), 8u);
  EXPECT_EQ(faulty.order[1], second);
  EXPECT_EQ(faulty.legs[1].failure, ServiceFailure::timeout);
  const auto info = replanning.info();
  EXPECT_EQ(info.at(0), (std::pair<std::string, std::string>{"plans", "2"}));
}

TEST(IlsPolicy, PlansEveryRoundFromItsStateAndRefusesBadOptions) {
  Rng layouts(4);
  const DecisionProblem p(test::random_grid_problem(layouts, 7));
  Rng rng(1);
  IlsPolicy ils(p, 0.95, IlsSettings{}, rng);
  // A round that starts with nodes 2 and 5 given up, priorities changed: the plan covers the others only.
  const State round = p.initial_state(std::vector<int>{4, 1, 0, 2, 3, 0, 1}, 0);
  ils.begin_episode({});
  State s = round;
  std::vector<int> visited;
  while (!DecisionProblem::is_terminal(s)) {
    const int node = ils.choose(s);
    ASSERT_TRUE(DecisionProblem::is_waiting(s, node));
    visited.push_back(node);
    s = p.next_state(s, node);
  }
  EXPECT_EQ(visited.size(), 5u);
  OptimalPolicy optimal(p, 0.95);
  EXPECT_NEAR(ils.planned_return(), optimal.value(round), 1e-9 * std::abs(optimal.value(round)));

  const PolicyInfo& info = PolicyRegistry::global().at("ils");
  PolicyOptions bad("ils", {{"iterations", "-1"}, {"restarts", "0"}, {"time_limit_s", "2"}});
  Rng r(1);
  LearningParams learning;
  try {
    info.make(PolicyContext{p, learning, bad, r});
    ADD_FAILURE() << "accepted iterations = -1";
  } catch (const SettingError& e) {
    EXPECT_EQ(e.key(), "ils.iterations");
  }
}

// [ils] replan = true plans again at every decision, and on the mean channel its tour still earns the
// exact optimum (each plan from the current state, warm-started from the rest of the last tour).
TEST(IlsPolicy, ReplanningAtEveryDecisionPlansOnceADecision) {
  Rng layouts(5);
  const DecisionProblem p(test::random_grid_problem(layouts, 10, 8));
  OptimalPolicy optimal(p, 0.95);
  const double optimum = optimal.value(p.initial_state());
  Rng rng(3);
  IlsPolicy ils(p, 0.95, IlsSettings{}, rng);
  ils.set_replan_every_decision(true);
  const Evaluation e = evaluate(ils, p);
  EXPECT_NEAR(e.totals.discounted_return, optimum, 1e-9 * std::abs(optimum));
  std::string plans;
  for (const auto& [key, value] : ils.info()) {
    if (key == "plans") plans = value;
  }
  EXPECT_EQ(plans, "10");
  // Through the registry: the key is read and checked.
  const PolicyInfo& info = PolicyRegistry::global().at("ils");
  std::map<std::string, std::string> values;
  for (const PolicyOption& o : info.options) values[o.key] = o.default_value;
  values["replan"] = "true";
  const PolicyOptions options("ils", info.options, values);
  Rng rng2(3);
  const LearningParams learning;
  auto policy = info.make(PolicyContext{p, learning, options, rng2});
  const Evaluation again = evaluate(*policy, p);
  EXPECT_NEAR(again.totals.discounted_return, optimum, 1e-9 * std::abs(optimum));
  for (const auto& [key, value] : policy->info()) {
    if (key == "plans") {
      EXPECT_EQ(value, "10");
    }
  }
}

// The run's budget by hand: 2 s for 4 planners. A first plan shares what is left with the first plans still
// to come (2 / 4, then (2 - 0.5) / 3 = 0.5, then (1.5 - 0.2) / 2 = 0.65), a later plan leaves them their
// share too ((1.3 - 0.65) / (1 + 1) = 0.325 with one first plan to come), and once every planner has
// planned a plan may take all that is left; when nothing is left, the floor of 1 ms.
TEST(PlanningBudget, EachFirstPlanGetsItsShareAndLaterPlansWhatIsLeft) {
  PlanningBudget budget(2.0, 4);
  EXPECT_DOUBLE_EQ(budget.plan_limit_s(true), 0.5);
  budget.spend(0.5, true);
  EXPECT_DOUBLE_EQ(budget.plan_limit_s(true), 0.5);
  budget.spend(0.2, true);
  EXPECT_DOUBLE_EQ(budget.plan_limit_s(true), 0.65);
  budget.spend(0.65, true);
  EXPECT_DOUBLE_EQ(budget.plan_limit_s(false), 0.325);
  budget.spend(0.325, false);
  EXPECT_DOUBLE_EQ(budget.plan_limit_s(true), 0.325);
  budget.spend(0.3, true);
  EXPECT_NEAR(budget.plan_limit_s(false), 0.025, 1e-12);  // every first plan made: all that is left
  budget.spend(0.1, false);
  EXPECT_DOUBLE_EQ(budget.plan_limit_s(false), 0.001);
  EXPECT_NEAR(budget.used_s(), 2.075, 1e-12);
  EXPECT_DOUBLE_EQ(PlanningBudget(0.0, 4).plan_limit_s(true), 0.0);      // no budget: no limit
  EXPECT_DOUBLE_EQ(PlanningBudget(0.0004, 1).plan_limit_s(true), 0.0004);  // the floor is never above the budget
  PlanningBudget spent(0.0004, 1);
  spent.spend(1.0, true);
  EXPECT_DOUBLE_EQ(spent.plan_limit_s(false), 0.0004);
}

// Two UAVs of a shared pool, deciding in turn from their views of one claim board (no engine): the first
// plans the 12 waiting nodes and keeps its share, the start of its tour, ceil(12 / 2) = 6 nodes; the
// second finds 11 waiting, 6 of them not reserved (the first's 6 less the one it claimed are 5), which are
// its share, ceil(11 / 2) = 6. The shares are disjoint, so neither takes a node of the other's tour, and
// each serves its 6 with its one plan: every node once, one plan each.
TEST(IlsPolicy, TwoUavsOfASharedPoolPlanTheirSharesOnce) {
  Rng layouts(6);
  const DecisionProblem p(test::random_grid_problem(layouts, 12));
  Rng r0(1), r1(2);
  IlsPolicy first(p, 0.95, IlsSettings{}, r0), second(p, 0.95, IlsSettings{}, r1);
  IlsPolicy* fleet[] = {&first, &second};
  IlsPolicy::join_fleet(fleet, true);
  EXPECT_EQ(&first.budget(), &second.budget());
  std::vector<int> priorities;
  for (int i = 0; i < p.node_count(); ++i) priorities.push_back(p.node(i).priority);
  ClaimBoard board(priorities, 2);
  IlsPolicy* uav[] = {&first, &second};
  int location[] = {0, 0};
  std::vector<int> served[2];
  for (IlsPolicy* ils : uav) ils->begin_episode({});
  State view;
  std::vector<int> shares[2];
  for (int turn = 0; board.done_count() < p.node_count(); ++turn) {
    const int u = turn % 2;
    board.view(p, u, location[u], 0.0, view);
    if (DecisionProblem::is_terminal(view)) continue;
    const int node = uav[u]->choose(view);
    board.claim(u, node);
    board.finish(u, node);
    if (turn < 2) {
      shares[u] = uav[u]->remaining_tour();
      shares[u].push_back(node);
    }
    served[u].push_back(node);
    location[u] = node + 1;
  }
  ASSERT_EQ(shares[0].size(), 6u);
  ASSERT_EQ(shares[1].size(), 6u);
  for (int node : shares[1]) EXPECT_EQ(std::count(shares[0].begin(), shares[0].end(), node), 0) << node;
  for (int u = 0; u < 2; ++u) {
    std::vector<int> a = served[u], b = shares[u];
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_EQ(a, b) << "uav " << u;
    EXPECT_EQ(uav[u]->info().at(0), (std::pair<std::string, std::string>{"plans", "1"})) << "uav " << u;
  }
}
