// ddqn's search ([ddqn] search_width > 1) with the shipped model: its tours against the greedy decoding's
// and the exact optimum, what the world measures against what it planned, its time budget, replanning after
// a failed visit and in each round. Engine-free (the model world).

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <numeric>

#include "test_support.hpp"
#include "uavsim/policy/ddqn/ddqn_model.hpp"
#include "uavsim/policy/ddqn/ddqn_policy.hpp"
#include "uavsim/policy/optimal.hpp"
#include "uavsim/policy/registry.hpp"
#include "uavsim/run/model_world.hpp"
#include "uavsim/run/training.hpp"

using namespace uavsim;

namespace {

// A layout of the shipped model's distribution: n nodes on the cells of a grid of the paper's density (6
// cells of 50 m a node), the UAV at the corner, a battery that never needs a swap.
DecisionProblem::Config layout(int n, Rng& rng) {
  int cells = 1;
  while (cells * cells < 6 * n) ++cells;
  DecisionProblem::Config c = test::random_grid_problem(rng, n, cells);
  c.uav_battery.capacity_j = 1e12;
  return c;
}

// The shipped model served on `p` by the registry, as a run makes it, with `values` over the defaults.
std::unique_ptr<Policy> served(const DecisionProblem& p, Rng& rng, std::map<std::string, std::string> values) {
  const PolicyInfo& info = PolicyRegistry::global().at("ddqn");
  for (const PolicyOption& o : info.options) values.emplace(o.key, o.default_value);
  LearningParams learning;
  return info.make(PolicyContext{p, learning, PolicyOptions("ddqn", values), rng});
}

DdqnPolicy& as_ddqn(Policy& policy) { return dynamic_cast<DdqnPolicy&>(policy); }

Evaluation evaluate(Policy& policy, const DecisionProblem& problem, const FaultPlan* faults = nullptr) {
  ModelWorld world(problem, faults);
  PolicyRecord record;
  train_and_evaluate(problem, 0.95, TrainingSchedule{0, {}}, policy, world, record);
  return record.evaluation;
}

std::string info_value(const Policy& policy, const std::string& key) {
  for (const auto& [k, v] : policy.info()) {
    if (k == key) return v;
  }
  return "";
}

}  // namespace

// On generated layouts of 20 to 60 nodes, the tour of width 4 earns, as the world measures it, at least what
// the greedy decoding's (width 1) earns, and what it planned; width 1 makes no plan.
TEST(DdqnSearch, EarnsAtLeastTheGreedyDecodingAndWhatItPlanned) {
  Rng layouts(21);
  int better = 0;
  for (int i = 0; i < 6; ++i) {
    const DecisionProblem p(layout(20 + 8 * i, layouts));
    Rng r1(1), r4(1);
    auto greedy = served(p, r1, {});
    auto search = served(p, r4, {{"search_width", "4"}});
    const double j1 = evaluate(*greedy, p).totals.discounted_return;
    const double j4 = evaluate(*search, p).totals.discounted_return;
    EXPECT_GE(j4, j1 - 1e-9 * std::abs(j1)) << "layout " << i;
    better += j4 > j1 + 1e-9 * std::abs(j1);
    EXPECT_NEAR(j4, as_ddqn(*search).planned_return(), 1e-9 * std::abs(j4)) << "layout " << i;
    EXPECT_EQ(info_value(*search, "plans"), "1");
    EXPECT_EQ(info_value(*greedy, "plans"), "");
  }
  EXPECT_GE(better, 3);  // the search is not the greedy decoding by another name
}

// On small layouts (6 to 8 nodes), width 16 with the polish flies the exact optimum (by dynamic programming)
// on at least 90% of them.
TEST(DdqnSearch, FliesTheExactOptimumOnMostSmallLayouts) {
  Rng layouts(7);
  const int count = 30;
  int optimal_tours = 0;
  for (int i = 0; i < count; ++i) {
    const DecisionProblem p(layout(6 + i % 3, layouts));
    OptimalPolicy optimal(p, 0.95);
    const double optimum = optimal.value(p.initial_state());
    Rng rng(1);
    auto search = served(p, rng, {{"search_width", "16"}});
    const double j = evaluate(*search, p).totals.discounted_return;
    EXPECT_LE(j, optimum + 1e-9 * std::abs(optimum)) << "layout " << i;
    optimal_tours += j >= optimum - 1e-9 * std::abs(optimum);
  }
  EXPECT_GE(optimal_tours, count * 9 / 10);
}

// search_time_s bounds the plan: width 1000 on 100 nodes makes 100 rollouts and a polish unbounded; with a
// budget of 30 ms it stops within one rollout and one neighbourhood scan of it (one rollout's time measured
// here as the plan of a budget too small for a second), and says it was cut short.
TEST(DdqnSearch, TheTimeBudgetBoundsThePlan) {
  Rng layouts(5);
  const DecisionProblem p(layout(100, layouts));
  const auto plan_s = [&](const std::string& budget_s) {
    Rng rng(1);
    auto search = served(p, rng, {{"search_width", "1000"}, {"search_time_s", budget_s}});
    search->begin_episode({});
    search->choose(p.initial_state());
    return std::pair{as_ddqn(*search).last_plan_s(), info_value(*search, "time_limited_plans")};
  };
  const auto [one_rollout_s, one_limited] = plan_s("1e-9");
  EXPECT_EQ(one_limited, "1");
  const auto [unbounded_s, unbounded_limited] = plan_s("0");
  EXPECT_EQ(unbounded_limited, "0");
  const double budget_s = 0.03;
  ASSERT_GT(unbounded_s, 3 * budget_s) << "the unbounded plan is too quick for this test";
  const auto [bounded_s, bounded_limited] = plan_s("0.03");
  EXPECT_EQ(bounded_limited, "1");
  EXPECT_LE(bounded_s, budget_s + 2 * one_rollout_s + 0.01);
}

// A node that is silent when the UAV arrives fails its visit: the search plans again from there, warm-started
// with the rest of its tour, and serves every other node.
TEST(DdqnSearch, ReplansAfterAFailedVisit) {
  Rng layouts(3);
  DecisionProblem::Config config = layout(12, layouts);
  config.hover_timeout_s = 5.0;
  const DecisionProblem p(config);
  Rng rng(2);
  auto clean = served(p, rng, {{"search_width", "4"}});
  const Evaluation tour = evaluate(*clean, p);
  const int second = tour.order[1];
  FaultPlan faults;
  faults.add({FaultKind::silent, second, 0.0});
  Rng rng2(2);
  auto replanning = served(p, rng2, {{"search_width", "4"}});
  const Evaluation faulty = evaluate(*replanning, p, &faults);
  ASSERT_EQ(faulty.order.size(), 12u);
  EXPECT_EQ(faulty.order[1], second);
  EXPECT_EQ(faulty.legs[1].failure, ServiceFailure::timeout);
  EXPECT_EQ(info_value(*replanning, "plans"), "2");
  EXPECT_EQ(info_value(*clean, "plans"), "1");
}

// A round that starts with two nodes given up and priorities changed: the plan covers the others only, and
// at width 16 on 7 nodes it is the round's exact optimum.
TEST(DdqnSearch, PlansARoundOverTheNodesStillWaiting) {
  Rng layouts(4);
  const DecisionProblem p(layout(7, layouts));
  Rng rng(1);
  auto search = served(p, rng, {{"search_width", "16"}});
  const State round = p.initial_state(std::vector<int>{4, 1, 0, 2, 3, 0, 1}, 0);
  search->begin_episode({});
  State s = round;
  int visited = 0;
  while (!DecisionProblem::is_terminal(s)) {
    const int node = search->choose(s);
    ASSERT_TRUE(DecisionProblem::is_waiting(s, node));
    ++visited;
    s = p.next_state(s, node);
  }
  EXPECT_EQ(visited, 5);
  OptimalPolicy optimal(p, 0.95);
  EXPECT_NEAR(as_ddqn(*search).planned_return(), optimal.value(round), 1e-9 * std::abs(optimal.value(round)));
}

// The candidate view (search_candidates = C): a search's decision in a state of more than C waiting nodes
// scores exactly the C waiting nodes nearest the UAV (found here by sorting every waiting node by distance),
// with the values the shipped network gives those C rows of the whole state's features alone (computed here
// from the model file, features and views directly), which are not the values it gives them among all the
// waiting nodes; with C at least the waiting nodes, a search's values are the policy's.
TEST(DdqnSearch, TheCandidateViewScoresTheNearestNodesOnly) {
  Rng layouts(11);
  const DecisionProblem p(layout(60, layouts));
  const int c = 25;
  Rng rng(1);
  auto policy = served(p, rng, {{"search_candidates", std::to_string(c)}});
  State s = p.initial_state();
  for (const int node : {7, 31, 2}) s = p.next_state(s, node);  // the UAV over node 2, 57 waiting
  ASSERT_GT(s.waiting_count, c);

  std::vector<int> nearest;
  for_each_waiting(s, [&](int node) { nearest.push_back(node); });
  std::stable_sort(nearest.begin(), nearest.end(),
                   [&](int a, int b) { return p.distance_m(s.location, a) < p.distance_m(s.location, b); });
  nearest.resize(c);
  std::sort(nearest.begin(), nearest.end());
  std::vector<int> nodes;
  const std::vector<float> q = as_ddqn(*policy).search_values(s, nodes);
  ASSERT_EQ(nodes, nearest);
  ASSERT_EQ(q.size(), static_cast<std::size_t>(c));

  // The network on those rows of the whole state's features, the mean over the default views (mirror: the
  // state and its mirror in x = y).
  const DdqnModel model = read_ddqn_model(shipped_ddqn_model_path());
  nn::SetQNetwork<float> network(model.network);
  network.set_parameters(model.parameters);
  const DdqnFeatures features(p, 0.95);
  std::vector<int> all;
  std::vector<float> rows, globals;
  features.compute(s, all, rows, globals);
  constexpr int f = DdqnFeatures::kNodeFeatures;
  std::vector<float> chosen;
  for (std::size_t row = 0; row < all.size(); ++row) {
    if (std::binary_search(nearest.begin(), nearest.end(), all[row])) {
      chosen.insert(chosen.end(), rows.begin() + static_cast<long>(row * f), rows.begin() + static_cast<long>((row + 1) * f));
    }
  }
  const Eigen::Map<const nn::Vector<float>> g(globals.data(), DdqnFeatures::kStateFeatures);
  std::vector<double> expected(c, 0.0);
  for (const int view : {0, 1}) {
    std::vector<float> v = chosen;
    DdqnFeatures::to_view(view, v);
    const Eigen::Map<const nn::RowMatrix<float>> items(v.data(), c, f);
    const std::span<const float> qv = network.q_values(items, g);
    for (int i = 0; i < c; ++i) expected[i] += qv[i] / 2.0;
  }
  const std::vector<float> whole = as_ddqn(*policy).q_values(s);  // every waiting node, in index order
  double largest_difference = 0.0;
  for (int i = 0; i < c; ++i) {
    EXPECT_NEAR(q[i], expected[i], 1e-5 * (1.0 + std::abs(expected[i]))) << "node " << nodes[i];
    const auto row = std::find(all.begin(), all.end(), nodes[i]) - all.begin();
    largest_difference = std::max(largest_difference, std::abs(static_cast<double>(whole[row]) - q[i]));
  }
  EXPECT_GT(largest_difference, 1e-3);  // the attention over all 57 nodes gives other values

  Rng rng2(1);
  auto wide = served(p, rng2, {{"search_candidates", "57"}});
  EXPECT_EQ(as_ddqn(*wide).search_values(s, nodes), as_ddqn(*wide).q_values(s));
  EXPECT_EQ(nodes, all);
}

// With the candidate view (C = 15 on 60 nodes) the plan is still a tour of every node, and the world earns
// what it planned (valued exactly on the whole problem); with C = 60 the view never applies, and the plan
// is the one without it (C = 0), to the bit; with C = 15 it is another.
TEST(DdqnSearch, ACandidateViewPlanIsATourValuedExactly) {
  Rng layouts(12);
  const DecisionProblem p(layout(60, layouts));
  const auto fly = [&](const std::string& candidates) {
    Rng rng(3);
    auto search = served(p, rng, {{"search_width", "8"}, {"search_candidates", candidates}});
    const Evaluation e = evaluate(*search, p);
    EXPECT_EQ(info_value(*search, "plans"), "1");
    return std::pair{e, as_ddqn(*search).planned_return()};
  };
  const auto [viewed, viewed_planned] = fly("15");
  std::vector<int> served_nodes = viewed.order;
  std::sort(served_nodes.begin(), served_nodes.end());
  std::vector<int> every(60);
  std::iota(every.begin(), every.end(), 0);
  EXPECT_EQ(served_nodes, every);
  const double j = viewed.totals.discounted_return;
  EXPECT_NEAR(j, viewed_planned, 1e-9 * std::abs(j));

  const auto [unviewed, unviewed_planned] = fly("0");
  const auto [all_60, all_60_planned] = fly("60");
  EXPECT_EQ(all_60.order, unviewed.order);
  EXPECT_EQ(all_60.totals.discounted_return, unviewed.totals.discounted_return);
  EXPECT_NE(viewed.order, unviewed.order);
}
