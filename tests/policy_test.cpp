// Unit tests of the policies in the engine-free model world: greedy by hand, the exact optimum against
// brute force, the learners against the optimum under the paper's schedule, the registry.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <numeric>

#include "test_support.hpp"
#include "uavsim/common/errors.hpp"
#include "uavsim/policy/action_selection.hpp"
#include "uavsim/policy/double_q.hpp"
#include "uavsim/policy/greedy.hpp"
#include "uavsim/policy/optimal.hpp"
#include "uavsim/policy/q_learning.hpp"
#include "uavsim/policy/q_table.hpp"
#include "uavsim/policy/random_policy.hpp"
#include "uavsim/policy/registry.hpp"
#include "uavsim/run/model_world.hpp"
#include "uavsim/run/training.hpp"

using namespace uavsim;

namespace {

std::vector<int> greedy_order(const DecisionProblem& problem) {
  GreedyPolicy greedy(problem);
  ModelWorld world(problem);
  PolicyRecord record;
  train_and_evaluate(problem, 0.95, TrainingSchedule{0, {}}, greedy, world, record);
  return record.evaluation.order;
}

/// sum_k gamma^k R_k of serving the nodes in `order`, from the initial state.
double discounted_return(const DecisionProblem& problem, const std::vector<int>& order, double gamma) {
  State s = problem.initial_state();
  double total = 0.0;
  double discount = 1.0;
  for (int node : order) {
    total += discount * problem.step(s, node).revenue;
    discount *= gamma;
    s = problem.next_state(s, node);
  }
  return total;
}

double brute_force_optimum(const DecisionProblem& problem, double gamma) {
  std::vector<int> order(problem.node_count());
  std::iota(order.begin(), order.end(), 0);
  double best = -INFINITY;
  do {
    best = std::max(best, discounted_return(problem, order, gamma));
  } while (std::next_permutation(order.begin(), order.end()));
  return best;
}

DecisionProblem::Config layout(std::vector<std::pair<double, double>> positions, std::vector<int> priorities) {
  DecisionProblem::Config c;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    c.nodes.push_back({{positions[i].first, positions[i].second}, priorities[i], 0.0});
  }
  return c;
}

}  // namespace

TEST(Greedy, NearestFirstIgnoringPriority) {
  const DecisionProblem p(layout({{100, 0}, {10, 0}, {50, 0}, {0, 300}}, {4, 1, 1, 4}));
  EXPECT_EQ(greedy_order(p), (std::vector<int>{1, 2, 0, 3}));
}

TEST(Greedy, TiesGoToTheLowestIndex) {
  // node-2 and node-3 are both 50 m from the start; from node-2, node-4 and node-5 are both 50 m away.
  const DecisionProblem p(layout({{100, 100}, {50, 0}, {0, 50}, {80, 40}, {50, -50}}, {1, 2, 3, 4, 1}));
  EXPECT_EQ(greedy_order(p), (std::vector<int>{1, 3, 0, 2, 4}));
  // Exact ties on a symmetric layout.
  const DecisionProblem sym(layout({{0, 10}, {10, 0}}, {1, 1}));
  EXPECT_EQ(greedy_order(sym), (std::vector<int>{0, 1}));
}

TEST(Optimal, EqualsBruteForceOnRandomSmallInstances) {
  Rng rng(2024);
  const RevenueWeights weight_sets[] = {{30, 7.5, 0.1}, {30000, 7.5, 0.1}, {30, 750, 0.1}, {30, 7.5, 100}};
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 2 + trial % 6;  // 2..7 nodes
    const double gamma = trial % 5 == 0 ? 1.0 : 0.95 - 0.2 * (trial % 3);
    const DecisionProblem p(test::random_grid_problem(rng, n, 6, weight_sets[trial % 4]));
    OptimalPolicy optimal(p, gamma);
    const double exact = brute_force_optimum(p, gamma);
    EXPECT_NEAR(optimal.value(p.initial_state()), exact, 1e-9 * std::abs(exact)) << "trial " << trial;

    // Following its own choices achieves that value.
    ModelWorld world(p);
    PolicyRecord record;
    train_and_evaluate(p, gamma, TrainingSchedule{0, {}}, optimal, world, record);
    EXPECT_NEAR(record.evaluation.totals.discounted_return, exact, 1e-9 * std::abs(exact)) << "trial " << trial;
  }
}

TEST(Optimal, RebuildsForNewPriorities) {
  const DecisionProblem p(layout({{10, 0}, {200, 0}}, {1, 1}));
  OptimalPolicy optimal(p, 0.95);
  EXPECT_EQ(optimal.choose(p.initial_state()), 0);
  // With node-2 at very high priority and a large w1-like incentive the choice may change; the value must
  // equal brute force over the same priorities.
  const State changed = p.initial_state(std::vector<int>{1, 4});
  const double v = optimal.value(changed);
  const double serve_1_first = p.step(changed, 0).revenue + 0.95 * p.step(p.next_state(changed, 0), 1).revenue;
  const double serve_2_first = p.step(changed, 1).revenue + 0.95 * p.step(p.next_state(changed, 1), 0).revenue;
  EXPECT_DOUBLE_EQ(v, std::max(serve_1_first, serve_2_first));
}

TEST(Optimal, RefusesTooManyNodes) {
  DecisionProblem::Config c;
  for (int i = 0; i < 23; ++i) c.nodes.push_back({{10.0 * i, 0.0}, 1, {}});
  const DecisionProblem p(c);
  EXPECT_THROW(OptimalPolicy(p, 0.95), InputError);
}

TEST(Optimal, SaysWhichProblemItSolved) {
  DecisionProblem::Config c;
  for (int i = 0; i < 3; ++i) c.nodes.push_back({{10.0 * (i + 1), 0.0}, 1, {}});
  EXPECT_EQ(OptimalPolicy(DecisionProblem(c), 0.95).info().at(0).second.rfind("exact optimum", 0), 0u);
  c.nodes[1].service.generation_bps = 800.0;
  c.nodes[1].service.rate_bps = 250000.0;
  c.nodes[1].service.buffer_bytes = 1e6;
  const DecisionProblem sensing(c);
  OptimalPolicy optimal(sensing, 0.95);
  EXPECT_TRUE(optimal.solves_fixed_service_approximation());
  EXPECT_EQ(optimal.info().at(0).second.rfind("optimum of the fixed-service problem", 0), 0u);
}

// The tabular learners key their rows by (location, Omega): up to 25 nodes (kMaxKeyedNodes), and a clear
// refusal at 26, where (n + 1) 5^n passes 2^64 and different states would share a row.
TEST(Learners, TabularKeysStopAtTwentyFiveNodes) {
  auto line_of = [](int n) {
    DecisionProblem::Config c;
    for (int i = 0; i < n; ++i) c.nodes.push_back({{10.0 * i, 0.0}, 1, {}});
    return DecisionProblem(c);
  };
  const DecisionProblem p25 = line_of(25);
  const DecisionProblem p26 = line_of(26);
  Rng rng(1);
  EXPECT_NO_THROW(DoubleQPolicy(p25, LearningParams{}, DoubleQPolicy::Selector::random, rng));
  EXPECT_NO_THROW(QLearningPolicy(p25, LearningParams{}, rng));
  for (auto make : {+[](const DecisionProblem& p, Rng& r) { DoubleQPolicy(p, LearningParams{}, DoubleQPolicy::Selector::random, r); },
                    +[](const DecisionProblem& p, Rng& r) { QLearningPolicy(p, LearningParams{}, r); }}) {
    try {
      make(p26, rng);
      ADD_FAILURE() << "26 nodes accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("at most 25 nodes; the scenario has 26"), std::string::npos) << e.what();
    }
  }
}

namespace {
/// How many of `scenarios` generated 6-node problems `make` gets within 1% of the optimum's discounted
/// return, trained under the paper's schedule (8000 episodes, epsilon 1 to 1000, 0 at 6400).
template <class Make>
int within_one_percent_of_optimal(int scenarios, std::uint64_t seed, Make make) {
  Rng layouts(seed);
  int hits = 0;
  for (int i = 0; i < scenarios; ++i) {
    const DecisionProblem p(test::random_grid_problem(layouts, 6));
    const double optimum = OptimalPolicy(p, 0.95).value(p.initial_state());
    Rng rng = Rng::for_stream(seed, "learner-" + std::to_string(i));
    auto learner = make(p, rng);
    ModelWorld world(p);
    PolicyRecord record;
    train_and_evaluate(p, 0.95, TrainingSchedule{}, *learner, world, record);
    const double achieved = record.evaluation.totals.discounted_return;
    if (std::abs(achieved - optimum) <= 0.01 * std::abs(optimum)) ++hits;
  }
  return hits;
}
}  // namespace

TEST(DoubleQ, RandomSelectorReachesTheOptimumOnNineteenOfTwenty) {
  const int hits = within_one_percent_of_optimal(20, 7, [](const DecisionProblem& p, Rng& rng) {
    return std::make_unique<DoubleQPolicy>(p, LearningParams{}, DoubleQPolicy::Selector::random, rng);
  });
  EXPECT_GE(hits, 19);
}

TEST(DoubleQ, AlgorithmOneAsPrintedFallsShort) {
  // The measured finding of docs/model.md: toggling the table after every step leaves each table blind to
  // half the depths, and the printed variant reaches the optimum far less often than van Hasselt's.
  auto count = [](DoubleQPolicy::Selector selector) {
    return within_one_percent_of_optimal(20, 7, [selector](const DecisionProblem& p, Rng& rng) {
      return std::make_unique<DoubleQPolicy>(p, LearningParams{}, selector, rng);
    });
  };
  const int alternate = count(DoubleQPolicy::Selector::alternate);
  const int random = count(DoubleQPolicy::Selector::random);
  RecordProperty("alternate_within_1pct", alternate);
  RecordProperty("random_within_1pct", random);
  std::printf("within 1%% of the optimum: alternate %d/20, random %d/20\n", alternate, random);
  EXPECT_LT(alternate, random);
  EXPECT_LE(alternate, 15);
}

TEST(QLearning, ReachesTheOptimumOnMostScenarios) {
  const int hits = within_one_percent_of_optimal(10, 11, [](const DecisionProblem& p, Rng& rng) {
    return std::make_unique<QLearningPolicy>(p, LearningParams{}, rng);
  });
  EXPECT_GE(hits, 9);
}

TEST(Learners, SameSeedSameResult) {
  Rng layouts(3);
  const DecisionProblem p(test::random_grid_problem(layouts, 6));
  auto run = [&](std::uint64_t seed) {
    Rng rng(seed);
    DoubleQPolicy policy(p, LearningParams{}, DoubleQPolicy::Selector::random, rng);
    ModelWorld world(p);
    PolicyRecord record;
    train_and_evaluate(p, 0.95, TrainingSchedule{500, {100, 400}}, policy, world, record);
    std::vector<double> revenues;
    for (const EpisodeRow& row : record.episodes) revenues.push_back(row.totals.revenue);
    return revenues;
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
}

TEST(QTable, HashedTableLearnsWhatTheDenseOneLearns) {
  QTable dense(1000, 4);
  QTable hashed(1000, 4, 0);
  EXPECT_TRUE(dense.dense());
  EXPECT_FALSE(hashed.dense());
  EXPECT_EQ(hashed.find(17), nullptr);
  EXPECT_EQ(dense.find(17)[2], 0.0);
  for (std::uint64_t key : {17u, 999u, 3u, 17u}) {
    dense.values(key)[key % 4] += 1.5;
    hashed.values(key)[key % 4] += 1.5;
  }
  for (std::uint64_t key : {17u, 999u, 3u}) {
    for (int a = 0; a < 4; ++a) EXPECT_EQ(dense.find(key)[a], hashed.find(key)[a]);
  }
  EXPECT_EQ(hashed.stored_states(), 3u);
  EXPECT_EQ(dense.find(17)[1], 3.0);
}

// The hashed table's cache of recent rows (a direct-mapped slot per key hash, grown from 256 to 16384 slots)
// must never give a key another key's row: 40 000 keys, far more than its slots, so that many share a slot
// and the cache grows through every size, are each given their own row, found again in any order, and hold
// what was written there (checked against a std::map kept alongside, and through find(), which reads the
// hash index alone).
TEST(QTable, TheCacheOfRecentRowsNeverGivesAKeyAnotherKeysRow) {
  constexpr int kWidth = 3;
  QTable table(std::uint64_t{1} << 40, kWidth, 0);
  ASSERT_FALSE(table.dense());
  std::map<std::uint64_t, double> written;
  Rng rng(7);
  std::vector<std::uint64_t> keys;
  for (int i = 0; i < 40000; ++i) {
    // Structured keys as state keys are (multiples of 5^k and small offsets), plus random ones.
    const std::uint64_t key = i % 2 == 0 ? static_cast<std::uint64_t>(i) * 15625 + i % 7
                                         : (static_cast<std::uint64_t>(rng.below(1u << 31)) << 8) + rng.below(256);
    keys.push_back(key);
  }
  for (int round = 0; round < 3; ++round) {
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const std::uint64_t key = keys[(i * 7919 + round * 104729) % keys.size()];
      double* values = table.values(key);
      const auto [it, fresh] = written.try_emplace(key, 0.0);
      ASSERT_EQ(values[1], it->second) << "key " << key << " was given a row holding another key's value";
      values[1] = it->second = static_cast<double>(key % 1000003) + round + 0.25;
    }
  }
  EXPECT_EQ(table.stored_states(), written.size());
  for (const auto& [key, value] : written) {
    ASSERT_NE(table.find(key), nullptr);
    ASSERT_EQ(table.find(key)[1], value);
    ASSERT_EQ(table.values(key)[1], value);
  }
}

TEST(Random, ChoosesOnlyWaitingNodesAndAllOfThem) {
  const DecisionProblem p(layout({{10, 0}, {20, 0}, {30, 0}, {40, 0}}, {1, 2, 3, 4}));
  Rng rng(1);
  RandomPolicy random(rng);
  const State s = p.next_state(p.initial_state(), 1);
  std::vector<int> seen(4, 0);
  for (int i = 0; i < 3000; ++i) ++seen[random.choose(s)];
  EXPECT_EQ(seen[1], 0);
  for (int node : {0, 2, 3}) EXPECT_NEAR(seen[node], 1000, 120);
}

TEST(Registry, BuiltInsAreRegistered) {
  for (const char* name : {"greedy", "double-q", "q-learning", "random", "optimal", "ils"}) {
    EXPECT_NE(PolicyRegistry::global().find(name), nullptr) << name;
  }
  EXPECT_EQ(PolicyRegistry::section_of("double-q"), "double_q");
}

TEST(Registry, UnknownNameListsTheValidOnes) {
  try {
    PolicyRegistry::global().at("dqn");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'dqn'"), std::string::npos);
    EXPECT_NE(message.find("double-q, greedy, ils, optimal, q-learning, random"), std::string::npos) << message;
  }
}

namespace {
class FarthestFirst final : public Policy {
 public:
  explicit FarthestFirst(const DecisionProblem& p) : p_(p) {}
  int choose(const State& s) override {
    int best = -1;
    for_each_waiting(s, [&](int n) {
      if (best < 0 || p_.distance_m(s.location, n) > p_.distance_m(s.location, best)) best = n;
    });
    return best;
  }

 private:
  const DecisionProblem& p_;
};
}  // namespace

TEST(Registry, AUserPolicyIsOneClassAndOneRegistration) {
  PolicyRegistry registry;
  registry.add({"farthest", "farthest node first", {},
                [](const PolicyContext& c) { return std::make_unique<FarthestFirst>(c.problem); }});
  EXPECT_THROW(registry.add({"farthest", "again", {}, [](const PolicyContext& c) {
                               return std::make_unique<FarthestFirst>(c.problem);
                             }}),
               InputError);
  EXPECT_THROW(registry.add({"Bad Name", "", {}, [](const PolicyContext& c) {
                               return std::make_unique<FarthestFirst>(c.problem);
                             }}),
               InputError);
  const DecisionProblem p(layout({{10, 0}, {100, 0}, {50, 0}}, {1, 1, 1}));
  Rng rng(1);
  const PolicyOptions options;
  auto policy = registry.at("farthest").make(PolicyContext{p, LearningParams{}, options, rng});
  ModelWorld world(p);
  PolicyRecord record;
  train_and_evaluate(p, 0.95, TrainingSchedule{0, {}}, *policy, world, record);
  EXPECT_EQ(record.evaluation.order, (std::vector<int>{1, 0, 2}));
}

TEST(EpisodeRunner, RejectsAPolicyThatPicksAServedNode) {
  class Stubborn final : public Policy {
   public:
    int choose(const State&) override { return 0; }
  };
  const DecisionProblem p(layout({{10, 0}, {20, 0}}, {1, 1}));
  Stubborn stubborn;
  ModelWorld world(p);
  PolicyRecord record;
  EXPECT_THROW(train_and_evaluate(p, 0.95, TrainingSchedule{0, {}}, stubborn, world, record), InputError);
}

TEST(Rng, StreamsAreStableAndIndependent) {
  Rng a = Rng::for_stream(1, "double-q");
  Rng b = Rng::for_stream(1, "double-q");
  Rng c = Rng::for_stream(1, "greedy");
  const auto x = a.uniform01();
  EXPECT_EQ(x, b.uniform01());
  EXPECT_NE(x, c.uniform01());
  EXPECT_GE(x, 0.0);
  EXPECT_LT(x, 1.0);
  Rng d(9);
  for (int i = 0; i < 1000; ++i) EXPECT_LT(d.below(7), 7u);
}

TEST(TrainingMonitor, SeesEveryEpisodeAndCanStopTraining) {
  class StopAt final : public TrainingMonitor {
   public:
    explicit StopAt(int stop) : stop_(stop) {}
    void on_episode(const std::string& policy, int done, int total) override {
      EXPECT_EQ(policy, "double-q");
      EXPECT_EQ(total, 500);
      EXPECT_EQ(done, seen_ + 1);
      seen_ = done;
    }
    bool stop_requested() const override { return seen_ >= stop_; }
    int seen_ = 0;

   private:
    int stop_;
  };
  const DecisionProblem p(layout({{10, 0}, {20, 0}, {30, 5}}, {1, 2, 3}));
  Rng rng(1);
  DoubleQPolicy policy(p, LearningParams{}, DoubleQPolicy::Selector::random, rng);
  ModelWorld world(p);
  PolicyRecord record;
  record.policy = "double-q";
  StopAt monitor(120);
  train_and_evaluate(p, 0.95, TrainingSchedule{500, {100, 400}}, policy, world, record, &monitor);
  EXPECT_EQ(monitor.seen_, 120);
  EXPECT_EQ(record.episodes.size(), 120u);
  EXPECT_TRUE(record.interrupted);
  EXPECT_TRUE(record.evaluation.order.empty());
}

namespace {
/// A problem of `n` nodes on a grid, priorities 1..4 in turn (no data: every step is its flight).
DecisionProblem grid_of(int n) {
  DecisionProblem::Config c;
  for (int i = 0; i < n; ++i) c.nodes.push_back({{20.0 + 40.0 * (i % 10), 20.0 + 40.0 * (i / 10)}, 1 + i % 4, 0.0});
  return DecisionProblem(c);
}

/// The waiting nodes, read from the priority vector alone: what the mask must say.
std::vector<int> waiting_by_hand(const State& s) {
  std::vector<int> nodes;
  for (int i = 0; i < static_cast<int>(s.priority.size()); ++i) {
    if (s.priority[i] != 0) nodes.push_back(i);
  }
  return nodes;
}
}  // namespace

// The waiting mask is kept with the priorities by every way a state changes (initial and assigned states,
// steps, nodes collected in range), up to 64 nodes and not beyond; and the selections that walk it give
// what a walk over the priority vector gives: the k-th waiting node, the first, and the argmax with its ties
// to the lowest index and a NaN first value kept.
TEST(ActionSelection, TheWaitingMaskAgreesWithThePriorities) {
  for (const int n : {1, 6, 63, 64, 65, 130}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const DecisionProblem p = grid_of(n);
    Rng walk = Rng::for_stream(7, "mask-walk");
    for (int episode = 0; episode < 20; ++episode) {
      State s = p.initial_state();
      if (episode % 4 == 1) {  // an assigned state, some nodes already served
        std::vector<std::uint8_t> priorities(n);
        for (auto& sp : priorities) sp = static_cast<std::uint8_t>(walk.below(5));
        p.assign_state(priorities, 0, 0.0, s);
      }
      while (!DecisionProblem::is_terminal(s)) {
        const std::vector<int> waiting = waiting_by_hand(s);
        std::uint64_t expected_mask = 0;
        if (n <= 64) {
          for (int node : waiting) expected_mask |= std::uint64_t{1} << node;
        }
        ASSERT_EQ(s.waiting_mask, expected_mask);
        std::vector<int> listed;
        for_each_waiting(s, [&](int node) { listed.push_back(node); });
        ASSERT_EQ(listed, waiting);
        ASSERT_EQ(first_waiting_node(s), waiting.front());

        // The k-th waiting node for the generator's k: two generators in step, one through the selection.
        Rng a = Rng::for_stream(static_cast<std::uint64_t>(episode), "pick");
        Rng b = a;
        const int picked = random_waiting_node(s, a);
        ASSERT_EQ(picked, waiting[b.below(static_cast<std::uint32_t>(waiting.size()))]);

        // The argmax over values with ties (a few distinct values), and with a NaN at the first waiting node.
        std::vector<double> value(n);
        for (auto& v : value) v = static_cast<double>(walk.below(3));
        int best = waiting.front();
        for (int node : waiting) {
          if (value[node] > value[best]) best = node;
        }
        ASSERT_EQ(best_waiting_node_by(s, [&](int node) { return value[node]; }), best);
        value[waiting.front()] = std::nan("");
        ASSERT_EQ(best_waiting_node_by(s, [&](int node) { return value[node]; }), waiting.front());

        const int next = waiting[walk.below(static_cast<std::uint32_t>(waiting.size()))];
        s = p.next_state(s, next, 1.0);
        if (s.waiting_count > 1 && walk.below(3) == 0) {  // one collected in range too
          const std::vector<int> left = waiting_by_hand(s);
          p.remove_waiting(s, left[walk.below(static_cast<std::uint32_t>(left.size()))]);
        }
      }
      EXPECT_EQ(s.waiting_mask, 0u);
      EXPECT_EQ(best_waiting_node_by(s, [](int) { return 0.0; }), -1);
    }
  }
}
