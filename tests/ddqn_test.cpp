// ddqn: its features by hand, its N-step transitions by hand, the model file, the settings check, and
// training: deterministic for a seed, and better than the network it started from. Engine-free; the
// trainings here run for seconds.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>

#include "test_support.hpp"
#include "uavsim/common/errors.hpp"
#include "uavsim/policy/ddqn/ddqn_model.hpp"
#include "uavsim/policy/ddqn/ddqn_policy.hpp"
#include "uavsim/policy/ddqn/features.hpp"
#include "uavsim/policy/ddqn/learner.hpp"
#include "uavsim/policy/optimal.hpp"
#include "uavsim/policy/registry.hpp"
#include "uavsim/run/episode.hpp"
#include "uavsim/run/model_world.hpp"
#include "uavsim/train/ddqn_trainer.hpp"

using namespace uavsim;

namespace {

/// Three nodes: (30, 40) priority 3, (30, 0) priority 1, (0, 80) priority 4; the UAV at (0, 0).
DecisionProblem::Config three_nodes() {
  DecisionProblem::Config c;
  c.nodes = {{{30.0, 40.0}, 3, {}}, {{30.0, 0.0}, 1, {}}, {{0.0, 80.0}, 4, {}}};
  return c;
}

/// A layout generator for training: n nodes on the cells of a grid of the paper's density.
DecisionProblem::Config grid(int nodes, std::uint64_t seed, bool) {
  Rng rng(seed);
  int cells = 1;
  while (cells * cells < 6 * nodes) ++cells;
  DecisionProblem::Config c = test::random_grid_problem(rng, nodes, cells);
  c.uav_battery.capacity_j = 1e12;
  return c;
}

/// A model of a small untrained network (widths 8, seed 3) with the settings of the three-node layout.
DdqnModel small_model() {
  nn::SetQConfig config;
  config.item_features = DdqnFeatures::kNodeFeatures;
  config.global_features = DdqnFeatures::kStateFeatures;
  config.encoder_width = config.context_width = config.scorer_width = 8;
  Rng rng(3);
  const nn::SetQNetwork<float> network(config, rng);
  DdqnModel model;
  model.network = config;
  model.parameters.assign(network.parameters().begin(), network.parameters().end());
  model.settings = ddqn_settings_of(DecisionProblem(three_nodes()), 0.95);
  return model;
}

DdqnTrainingPlan small_plan(long steps, std::uint64_t seed) {
  DdqnTrainingPlan plan;
  plan.learning.steps = steps;
  plan.learning.learning_starts = 200;
  plan.learning.replay_capacity = 5000;
  plan.learning.batch = 16;
  plan.learning.network.encoder_width = 16;
  plan.learning.network.context_width = 16;
  plan.learning.network.scorer_width = 16;
  plan.learning.epsilon_fraction = 0.3;
  plan.min_nodes = 5;
  plan.max_nodes = 8;
  plan.placement = Placement::cells;
  plan.layout = grid;
  plan.validate_every = steps / 2;
  plan.validation_seeds = 3;
  plan.seed = seed;
  return plan;
}

}  // namespace

// The features of the initial state, worked out from the layout: the bounding box of the nodes and the
// start is 30 x 80 m, so L = sqrt(2400 / 3) = 28.28 m and S = sqrt(2400) = 48.99 m.
TEST(DdqnFeatures, ByHandOnThreeNodes) {
  const DecisionProblem p(three_nodes());
  const DdqnFeatures features(p);
  const double L = std::sqrt(2400.0 / 3.0);
  const double S = std::sqrt(2400.0);
  EXPECT_DOUBLE_EQ(features.spacing_m(), L);
  EXPECT_DOUBLE_EQ(features.side_m(), S);
  std::vector<int> nodes;
  std::vector<float> f;
  std::vector<float> g;
  const State s = p.initial_state();
  const double scale = features.compute(s, nodes, f, g);
  // c(s) = w2 P T + w3 P(V) T + 4 w1, P = 8, T = L / 5.
  const double T = L / 5.0;
  EXPECT_NEAR(scale, 7.5 * 8 * T + 0.1 * p.flight_power_w() * T + 4 * 30.0, 1e-6);
  ASSERT_EQ(nodes, (std::vector<int>{0, 1, 2}));
  ASSERT_EQ(f.size(), 3u * DdqnFeatures::kNodeFeatures);
  const float* n1 = f.data();                                    // node-1 at (30, 40): 50 m away
  const float* n2 = f.data() + DdqnFeatures::kNodeFeatures;      // node-2 at (30, 0): 30 m, the nearest
  EXPECT_NEAR(n1[0], 50.0 / L, 1e-6);
  EXPECT_NEAR(n1[1], 0.75, 1e-7);
  // R of serving node-1 first: 30 * 3 - 7.5 * (1 + 4) * 10 s - 0.1 * P(V) * 10 s.
  EXPECT_NEAR(n1[2], (90.0 - 375.0 - p.flight_power_w()) / scale, 1e-6);
  EXPECT_NEAR(n1[4], 30.0 / 50.0, 1e-6);  // its direction from the UAV
  EXPECT_NEAR(n1[5], 40.0 / 50.0, 1e-6);
  EXPECT_NEAR(n1[7], 40.0 / L, 1e-6);  // its nearest neighbour, node-2, 40 m away
  EXPECT_EQ(n1[10], 0.0f);
  EXPECT_EQ(n2[10], 1.0f);
  EXPECT_NEAR(n1[11], 50.0 / 30.0 - 1.0, 1e-6);
  // Around node-2: node-1 (sp 3) 40 m and node-3 (sp 4) 85.44 m away.
  EXPECT_NEAR(n2[9], (3 * std::exp(-40.0 / L) + 4 * std::exp(-std::hypot(30.0, 80.0) / L)) / 4.0, 1e-6);
  // The state: 3 of 3 waiting, mean priority 8 / 3, centre of priority at (120 / 8, 440 / 8).
  EXPECT_NEAR(g[0], 1.0, 1e-7);
  EXPECT_NEAR(g[1], 8.0 / 12.0, 1e-7);
  EXPECT_NEAR(g[2], 3.0 / 60.0, 1e-7);  // K = 3 / (1 - 0.95) = 60
  EXPECT_NEAR(g[3], std::hypot(120.0 / 8, 440.0 / 8) / S, 1e-6);
  EXPECT_NEAR(g[4], std::hypot(120.0 / 8, 440.0 / 8) / L / 60.0, 1e-6);
  EXPECT_NEAR(g[5], 1.0 / 3.0, 1e-7);
  // After node-2: two waiting.
  features.compute(p.next_state(s, 1), nodes, f, g);
  EXPECT_EQ(nodes, (std::vector<int>{0, 2}));
  EXPECT_NEAR(f[0], 40.0 / L, 1e-6);
}

namespace {

/// `config` with every position (the nodes' and the UAV's) rotated or reflected as view `view` says
/// (features.hpp: x and y swapped for view & 1, x negated for & 2, y for & 4), then moved by (1000, 1000).
DecisionProblem::Config transformed(const DecisionProblem::Config& config, int view) {
  const auto move = [view](const Position& p) {
    double x = p.x();
    double y = p.y();
    if ((view & 1) != 0) std::swap(x, y);
    if ((view & 2) != 0) x = -x;
    if ((view & 4) != 0) y = -y;
    return Position{x + 1000.0, y + 1000.0};
  };
  DecisionProblem::Config out = config;
  out.start_m = move(config.start_m);
  for (NodeSite& site : out.nodes) site.position_m = move(site.position_m);
  return out;
}

/// The states of a tour of `problem` that serves its nodes in index order, up to its last decision (every
/// one has a waiting node).
std::vector<State> states_in_order(const DecisionProblem& problem) {
  std::vector<State> states{problem.initial_state()};
  for (int node = 0; node + 1 < problem.node_count(); ++node) states.push_back(problem.next_state(states.back(), node));
  return states;
}

}  // namespace

// A view of a state's features is the features of the same state of the layout rotated or reflected
// accordingly (and moved, which no feature sees): computed from the moved coordinates, not from the view.
TEST(DdqnFeatures, AViewIsTheFeaturesOfTheRotatedOrReflectedLayout) {
  const DecisionProblem::Config config = grid(14, 8, true);
  const DecisionProblem problem(config);
  const DdqnFeatures features(problem);
  const std::vector<State> states = states_in_order(problem);
  for (int view = 0; view < DdqnFeatures::kViews; ++view) {
    const DecisionProblem other(transformed(config, view));
    const DdqnFeatures other_features(other);
    const std::vector<State> other_states = states_in_order(other);
    for (std::size_t k = 0; k < states.size(); k += 3) {
      std::vector<int> nodes, other_nodes;
      std::vector<float> f, g, other_f, other_g;
      features.compute(states[k], nodes, f, g);
      other_features.compute(other_states[k], other_nodes, other_f, other_g);
      DdqnFeatures::to_view(view, f);
      ASSERT_EQ(nodes, other_nodes);
      ASSERT_EQ(f.size(), other_f.size());
      for (std::size_t i = 0; i < f.size(); ++i) {
        EXPECT_NEAR(f[i], other_f[i], 2e-5)
            << "view " << view << ", state " << k << ", feature " << i % DdqnFeatures::kNodeFeatures;
      }
      for (std::size_t i = 0; i < g.size(); ++i) EXPECT_NEAR(g[i], other_g[i], 2e-5) << "view " << view;
    }
  }
}

// Served with symmetry = dihedral, the Q-values are the mean of the network's own on the eight rotated
// and reflected layouts, and so the same on every one of them; the network alone is not invariant (which
// is what makes this test able to fail). mirror averages the layout and its mirror in x = y.
TEST(DdqnPolicy, SymmetricValuesAreTheMeanOverTheRotatedAndReflectedLayouts) {
  const DdqnModel model = small_model();
  const DecisionProblem::Config config = grid(9, 4, true);
  const auto network = [&] {
    auto n = std::make_unique<nn::SetQNetwork<float>>(model.network);
    n->set_parameters(model.parameters);
    return n;
  };
  Rng rng(1);
  std::vector<std::unique_ptr<DecisionProblem>> problems;
  for (int view = 0; view < DdqnFeatures::kViews; ++view) {
    problems.push_back(std::make_unique<DecisionProblem>(transformed(config, view)));
  }
  const auto values = [&](int view, DdqnSymmetry symmetry, std::size_t step) {
    DdqnPolicy policy(*problems[view], network(), rng, 0.95, symmetry);
    return policy.q_values(states_in_order(*problems[view])[step]);
  };
  for (std::size_t step : {0u, 4u}) {
    const std::vector<float> dihedral = values(0, DdqnSymmetry::dihedral, step);
    std::vector<double> mean(dihedral.size(), 0.0);
    for (int view = 0; view < DdqnFeatures::kViews; ++view) {
      const std::vector<float> alone = values(view, DdqnSymmetry::none, step);
      for (std::size_t i = 0; i < mean.size(); ++i) mean[i] += alone[i] / DdqnFeatures::kViews;
      const std::vector<float> symmetric = values(view, DdqnSymmetry::dihedral, step);
      for (std::size_t i = 0; i < mean.size(); ++i) EXPECT_NEAR(symmetric[i], dihedral[i], 1e-5) << "view " << view;
    }
    for (std::size_t i = 0; i < mean.size(); ++i) EXPECT_NEAR(dihedral[i], mean[i], 1e-5) << "node " << i;
    const std::vector<float> alone = values(0, DdqnSymmetry::none, step);
    const std::vector<float> mirrored = values(1, DdqnSymmetry::none, step);
    const std::vector<float> mirror = values(0, DdqnSymmetry::mirror, step);
    double largest_difference = 0.0;
    for (std::size_t i = 0; i < mean.size(); ++i) {
      EXPECT_NEAR(mirror[i], (alone[i] + mirrored[i]) / 2.0, 1e-5) << "node " << i;
      largest_difference = std::max(largest_difference, std::abs(static_cast<double>(alone[i]) - mirrored[i]));
    }
    EXPECT_GT(largest_difference, 1e-3) << "the network alone gave the mirrored layout the same values";
  }
}

// N = 2: the transitions of a three-step episode, by hand from the revenues and c(s).
TEST(DdqnLearner, StoresNStepTransitionsScaledByTheStatesRewardScale) {
  auto layout = std::make_shared<const DdqnLayout>(three_nodes());
  DdqnLearningSettings settings;
  settings.n_step = 2;
  settings.learning_starts = 1000;  // no update: only the memory is looked at
  settings.network.encoder_width = settings.network.context_width = settings.network.scorer_width = 8;
  Rng rng(1);
  DdqnLearner learner(settings, rng);
  const DecisionProblem& p = layout->problem;
  const State s0 = p.initial_state();
  const State s1 = p.next_state(s0, 1);
  const State s2 = p.next_state(s1, 0);
  const State s3 = p.next_state(s2, 2);
  const double r0 = p.step(s0, 1).revenue, r1 = p.step(s1, 0).revenue, r2 = p.step(s2, 2).revenue;
  learner.observe(layout, s0, 1, r0, s1);
  EXPECT_EQ(learner.stored(), 0u);  // one step: not yet an N-step transition
  learner.observe(layout, s1, 0, r1, s2);
  learner.observe(layout, s2, 2, r2, s3);
  learner.end_episode();
  ASSERT_EQ(learner.stored(), 3u);
  const auto& replay = learner.replay();
  const double c0 = layout->features.reward_scale(s0);
  const double c1 = layout->features.reward_scale(s1);
  const double c2 = layout->features.reward_scale(s2);
  EXPECT_EQ(replay[0].action, 1);
  EXPECT_NEAR(replay[0].reward, (r0 + 0.95 * r1) / c0, 1e-6);
  EXPECT_NEAR(replay[0].discount, 0.95 * 0.95 * c2 / c0, 1e-6);
  EXPECT_EQ(replay[0].to.location, s2.location);
  // The last two end at the terminal state: no bootstrap.
  EXPECT_NEAR(replay[1].reward, (r1 + 0.95 * r2) / c1, 1e-5);
  EXPECT_EQ(replay[1].discount, 0.0f);
  EXPECT_NEAR(replay[2].reward, r2 / c2, 1e-6);
  EXPECT_EQ(replay[2].discount, 0.0f);
  EXPECT_TRUE(DecisionProblem::is_terminal(replay[2].to));
}

// An episode cut short (max_episode_steps) with nodes still waiting: its last steps bootstrap on the last
// state, as a time limit should, instead of ending there as a terminal state would.
TEST(DdqnLearner, AnEpisodeCutShortBootstraps) {
  auto layout = std::make_shared<const DdqnLayout>(three_nodes());
  DdqnLearningSettings settings;
  settings.n_step = 3;
  settings.learning_starts = 1000;
  settings.network.encoder_width = settings.network.context_width = settings.network.scorer_width = 8;
  Rng rng(1);
  DdqnLearner learner(settings, rng);
  const DecisionProblem& p = layout->problem;
  const State s0 = p.initial_state();
  const State s1 = p.next_state(s0, 1);
  const State s2 = p.next_state(s1, 0);
  const double r0 = p.step(s0, 1).revenue, r1 = p.step(s1, 0).revenue;
  learner.observe(layout, s0, 1, r0, s1);
  learner.observe(layout, s1, 0, r1, s2);
  learner.end_episode();  // node-3 still waits
  ASSERT_EQ(learner.stored(), 2u);
  const double c0 = layout->features.reward_scale(s0);
  const double c1 = layout->features.reward_scale(s1);
  const double c2 = layout->features.reward_scale(s2);
  EXPECT_NEAR(learner.replay()[0].reward, (r0 + 0.95 * r1) / c0, 1e-6);
  EXPECT_NEAR(learner.replay()[0].discount, 0.95 * 0.95 * c2 / c0, 1e-6);
  EXPECT_NEAR(learner.replay()[1].reward, r1 / c1, 1e-6);
  EXPECT_NEAR(learner.replay()[1].discount, 0.95 * c2 / c1, 1e-6);
  EXPECT_EQ(learner.replay()[1].to.location, s2.location);
}

// Parameters that are finite but whose forward pass overflows float (all 1e38: the first layer's sums of
// 1e38-sized products are infinite) are refused when read, naming the file; 1e3 times the small model's
// parameters still load.
TEST(DdqnModel, AModelWhoseForwardPassOverflowsIsRefused) {
  DdqnModel model = small_model();
  std::fill(model.parameters.begin(), model.parameters.end(), 1e38f);
  try {
    parse_ddqn_model(ddqn_model_text(model), "huge.json");
    ADD_FAILURE() << "a model of 1e38s was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("huge.json: its network's output overflows", 0), 0u) << e.what();
  }
  DdqnModel scaled = small_model();
  for (float& p : scaled.parameters) p *= 1e3f;
  EXPECT_NO_THROW(parse_ddqn_model(ddqn_model_text(scaled), "scaled.json"));
}

// A training whose loss is not finite (a network of NaNs) stops at its first update with an error that says
// so, instead of writing a model that would serve nodes in index order.
TEST(DdqnTrainer, ALossThatIsNotFiniteStopsTraining) {
  DdqnTrainingPlan plan = small_plan(1000, 7);
  nn::SetQConfig network = plan.learning.network;  // the learner's: the feature layout's inputs
  network.item_features = DdqnFeatures::kNodeFeatures;
  network.global_features = DdqnFeatures::kStateFeatures;
  plan.initial_parameters.assign(nn::parameter_count(network), std::numeric_limits<float>::quiet_NaN());
  DdqnTrainer trainer(plan);
  try {
    trainer.train(nullptr, {}, {});
    ADD_FAILURE() << "a training of NaNs ended";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("the training diverged: the loss of update 1 (step ", 0), 0u) << what;
    EXPECT_NE(what.find(") is nan; no model written"), std::string::npos) << what;
  }
}

TEST(DdqnModel, FileRoundTripAndItsChecks) {
  DdqnModel model = small_model();
  const nn::SetQConfig& config = model.network;
  model.training = {{"nodes", "5-8"}};
  const std::string text = ddqn_model_text(model);
  const DdqnModel back = parse_ddqn_model(text, "m.json");
  EXPECT_EQ(back.network, config);
  EXPECT_EQ(back.parameters, model.parameters);  // float shortest text round-trips exactly
  EXPECT_EQ(back.settings, model.settings);
  EXPECT_EQ(back.settings.at("revenue.w2"), "7.5");
  EXPECT_EQ(ddqn_model_text(back), text);

  auto error = [](const std::string& t) {
    try {
      parse_ddqn_model(t, "m.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  auto replaced = [&](const std::string& from, const std::string& to) {  // the last occurrence of `from`
    std::string t = text;
    t.replace(t.rfind(from), from.size(), to);
    return t;
  };
  EXPECT_EQ(error("{}").rfind("m.json: not a uavsim ddqn model file", 0), 0u);
  EXPECT_NE(error(replaced("\"version\": 1", "\"version\": 9")).find("model file version 9"), std::string::npos);
  EXPECT_NE(error(replaced("\"node\": 12", "\"node\": 11")).find("feature layout"), std::string::npos);
  EXPECT_NE(error(replaced("\"parameters\": \"", "\"parameters\": \"1 ")).find("parameters; its network has"),
            std::string::npos);
  EXPECT_NE(error("not json").find("not a JSON file"), std::string::npos);

  // A run's settings against the model's.
  DecisionProblem::Config other = three_nodes();
  other.weights.w1 = 300.0;
  const auto mismatch = ddqn_settings_mismatch(model.settings, ddqn_settings_of(DecisionProblem(other), 0.9));
  ASSERT_EQ(mismatch.size(), 2u);
  EXPECT_EQ(mismatch[0], std::make_tuple(std::string("revenue.w1"), std::string("30"), std::string("300")));
  EXPECT_EQ(mismatch[1], std::make_tuple(std::string("training.gamma"), std::string("0.95"), std::string("0.9")));
}

TEST(DdqnPolicy, RefusesAMismatchUnlessTransferredAndSaysSo) {
  DdqnModel model = small_model();
  Rng rng(3);  // the policies' (greedy decoding draws nothing)
  const std::string path = ::testing::TempDir() + "uavsim-ddqn-model.json";
  {
    std::ofstream out(path);
    out << ddqn_model_text(model);
  }
  DecisionProblem::Config faster = three_nodes();
  faster.speed_mps = 8.0;
  const DecisionProblem p(faster);
  LearningParams learning;
  const PolicyInfo& info = PolicyRegistry::global().at("ddqn");
  auto options = [&](const std::string& transfer) {
    std::map<std::string, std::string> values;
    for (const PolicyOption& o : info.options) values[o.key] = o.default_value;
    values["model"] = path;
    values["transfer"] = transfer;
    return PolicyOptions("ddqn", values);
  };
  try {
    info.make(PolicyContext{p, learning, options("false"), rng});
    ADD_FAILURE() << "a model trained at 5 m/s served at 8 m/s";
  } catch (const SettingError& e) {
    EXPECT_EQ(e.key(), "ddqn.model");
    EXPECT_NE(std::string(e.what()).find("trained with uav.speed_mps = 5, this run has 8"), std::string::npos) << e.what();
  }
  const auto policy = info.make(PolicyContext{p, learning, options("true"), rng});
  const auto said = policy->info();
  EXPECT_NE(std::find(said.begin(), said.end(), std::pair<std::string, std::string>{"transfer.uav.speed_mps", "5 -> 8"}),
            said.end());
  // It serves: a waiting node at every decision, every node once.
  State s = p.initial_state();
  policy->begin_episode({});
  for (int k = 0; k < 3; ++k) {
    const int node = policy->choose(s);
    ASSERT_TRUE(DecisionProblem::is_waiting(s, node));
    s = p.next_state(s, node);
  }
  EXPECT_TRUE(DecisionProblem::is_terminal(s));
}

namespace {

struct CacheRun {
  std::vector<float> parameters;  // after the training
  std::vector<DdqnReplayEntry> replay;
  long cached_bytes = 0;
};

// 4000 steps of a small learner on 12-node grid layouts, epsilon-greedy, replay capacity `capacity`.
CacheRun train_with_cache(long feature_cache_mb, int capacity) {
  DdqnLearningSettings settings;
  settings.steps = 4000;
  settings.batch = 16;
  settings.learning_starts = 100;
  settings.replay_capacity = capacity;
  settings.network.encoder_width = settings.network.context_width = settings.network.scorer_width = 8;
  settings.feature_cache_mb = feature_cache_mb;
  Rng rng(11);
  DdqnLearner learner(settings, rng);
  Rng layouts(12);
  EpisodeResult result;
  for (int episode = 1; learner.steps() < settings.steps; ++episode) {
    auto layout = std::make_shared<const DdqnLayout>(grid(12, layouts.below(1000000), true));
    DdqnPolicy policy(layout, learner);
    ModelWorld world(layout->problem);
    EpisodeRunner(layout->problem, 0.95).run(policy, world, EpisodeContext{episode, learner.epsilon(), true}, false, result);
  }
  return {{learner.online().parameters().begin(), learner.online().parameters().end()}, learner.replay(),
          learner.cached_input_bytes()};
}

// What one state's cached inputs take (the learner's accounting: the struct and its floats).
long input_bytes(const DdqnStateInputs& inputs) {
  return static_cast<long>(sizeof(DdqnStateInputs) + (inputs.node_features.size() + inputs.state_features.size()) * sizeof(float));
}

}  // namespace

// The replay keeps each state's network inputs, computed once. They are the state's features, recomputed
// here; a state's inputs are shared by the transition that ends at it and the one that starts there; and
// training with them gives the very parameters that computing the features at every draw gives, also when
// the budget runs out midway (1 MiB holds fewer of these states than 4000 steps make; the test checks that
// the run has entries both with and without inputs).
TEST(DdqnLearner, CachedInputsAreTheStatesFeaturesAndChangeNoResult) {
  const CacheRun uncached = train_with_cache(0, 5000);
  const CacheRun cached = train_with_cache(4096, 5000);
  const CacheRun capped = train_with_cache(1, 5000);
  EXPECT_EQ(cached.parameters, uncached.parameters);
  EXPECT_EQ(capped.parameters, uncached.parameters);
  EXPECT_EQ(uncached.cached_bytes, 0);
  for (const DdqnReplayEntry& e : uncached.replay) EXPECT_TRUE(!e.from_inputs && !e.to_inputs);

  std::vector<int> nodes;
  std::vector<float> node_features, state_features;
  std::size_t shared = 0;
  for (std::size_t t = 0; t < cached.replay.size(); ++t) {
    const DdqnReplayEntry& e = cached.replay[t];
    ASSERT_TRUE(e.from_inputs && e.to_inputs) << "entry " << t;
    e.layout->features.compute(e.from, nodes, node_features, state_features);
    EXPECT_EQ(e.from_inputs->node_features, node_features) << "entry " << t;
    EXPECT_EQ(e.from_inputs->state_features, state_features) << "entry " << t;
    ASSERT_LT(e.action_row, static_cast<int>(nodes.size()));
    EXPECT_EQ(nodes[e.action_row], e.action) << "entry " << t;
    e.layout->features.compute(e.to, nodes, node_features, state_features);
    EXPECT_EQ(e.to_inputs->node_features, node_features) << "entry " << t;
    EXPECT_EQ(e.to_inputs->state_features, state_features) << "entry " << t;
    // N = 3: within an episode, entry t ends where entry t + 3 starts.
    if (t + 3 < cached.replay.size() && cached.replay[t + 3].layout == e.layout &&
        cached.replay[t + 3].from.waiting_count + 3 == e.from.waiting_count) {
      EXPECT_EQ(cached.replay[t + 3].from_inputs, e.to_inputs) << "entry " << t;
      ++shared;
    }
  }
  EXPECT_GT(shared, cached.replay.size() / 2);

  std::size_t without = 0;
  for (const DdqnReplayEntry& e : capped.replay) without += !e.from_inputs;
  EXPECT_GT(without, 500u) << "the 1 MiB budget did not run out";
  EXPECT_LT(without, capped.replay.size() - 500) << "the 1 MiB budget held almost nothing";
  EXPECT_LE(capped.cached_bytes, 1L << 20);
}

// The count of cached bytes follows the entries the ring overwrites: with 600 entries kept, after a whole
// episode (nothing pending), it is what the distinct inputs they hold take.
TEST(DdqnLearner, CachedBytesFollowTheEntriesKept) {
  const CacheRun run = train_with_cache(4096, 600);
  ASSERT_EQ(run.replay.size(), 600u);
  std::set<const DdqnStateInputs*> distinct;
  long bytes = 0;
  for (const DdqnReplayEntry& e : run.replay) {
    for (const DdqnStateInputs* inputs : {e.from_inputs.get(), e.to_inputs.get()}) {
      if (distinct.insert(inputs).second) bytes += input_bytes(*inputs);
    }
  }
  EXPECT_EQ(run.cached_bytes, bytes);
  EXPECT_GT(bytes, 600 * input_bytes(DdqnStateInputs{}));
}

// The cache's budget is refused outside 0 .. 2^30 MiB (a bound far beyond any machine's memory, which keeps
// its count of bytes from overflowing), in one line that names the key and the value.
TEST(DdqnLearner, RefusesACacheBudgetOutsideItsRange) {
  DdqnLearningSettings settings;
  settings.network.encoder_width = settings.network.context_width = settings.network.scorer_width = 8;
  Rng rng(1);
  for (long mb : {-1L, (1L << 30) + 1, 1L << 40}) {
    settings.feature_cache_mb = mb;
    try {
      DdqnLearner refused(settings, rng);
      ADD_FAILURE() << "accepted feature_cache_mb = " << mb;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()),
                "ddqn.feature_cache_mb = '" + std::to_string(mb) + "': must be in 0..1073741824 (0: no cache)");
    }
  }
  settings.feature_cache_mb = 1L << 30;
  EXPECT_NO_THROW(DdqnLearner(settings, rng));
}

// A demonstration episode stores ils's tour in the replay as the learner's own steps: on 7-node layouts
// (where ils finds the optimum) the stored one-step rewards, unscaled and discounted, add up to the
// optimum's value worked out by the dynamic programme, and the stored steps follow one another.
TEST(DdqnTrainer, ADemonstrationStoresTheTourOfIls) {
  Rng layouts(5);
  for (int i = 0; i < 4; ++i) {
    auto layout = std::make_shared<const DdqnLayout>(test::random_grid_problem(layouts, 7, 7));
    DdqnLearningSettings settings;
    settings.n_step = 1;
    settings.learning_starts = 1000;  // no update: only the memory is looked at
    settings.network.encoder_width = settings.network.context_width = settings.network.scorer_width = 8;
    Rng rng(i);
    DdqnLearner learner(settings, rng);
    DdqnDemonstrationPolicy demonstration(layout, learner, 0.95);
    ModelWorld world(layout->problem);
    EpisodeResult result;
    EpisodeRunner(layout->problem, 0.95).run(demonstration, world, EpisodeContext{1, 1.0, true}, false, result);
    const auto& replay = learner.replay();
    ASSERT_EQ(replay.size(), 7u);
    double discounted = 0.0, discount = 1.0;
    for (std::size_t t = 0; t < replay.size(); ++t) {
      EXPECT_TRUE(replay[t].demonstrated) << "step " << t;  // the margin loss applies to it
      discounted += discount * replay[t].reward * layout->features.reward_scale(replay[t].from);
      discount *= 0.95;
      if (t + 1 < replay.size()) {
        EXPECT_EQ(replay[t].to.location, replay[t + 1].from.location);
      }
    }
    OptimalPolicy optimal(layout->problem, 0.95);
    const double optimum = optimal.value(layout->problem.initial_state());
    EXPECT_NEAR(discounted, optimum, 1e-5 * std::abs(optimum)) << "layout " << i;
    EXPECT_TRUE(DecisionProblem::is_terminal(replay.back().to));
    // The learner's own episode on the same layout is not a demonstration.
    DdqnPolicy own(layout, learner);
    EpisodeRunner(layout->problem, 0.95).run(own, world, EpisodeContext{2, 1.0, true}, false, result);
    ASSERT_EQ(replay.size(), 14u);
    for (std::size_t t = 7; t < replay.size(); ++t) EXPECT_FALSE(replay[t].demonstrated) << "step " << t;
  }
}

// A few seconds of training on 5-8-node grids: the same seed gives the same model, bit for bit, and the
// trained network decodes better tours on the validation layouts than the one it started from.
TEST(DdqnTrainer, DeterministicAndLearns) {
  DdqnTrainer trainer(small_plan(6000, 7));
  Rng rng = Rng::for_stream(7, "ddqn-train");  // the trainer's own stream: its initial network
  DdqnLearningSettings settings = small_plan(6000, 7).learning;
  DdqnLearner untrained(settings, rng);
  const double before = trainer.validation_gap(untrained.online());
  const DdqnModel model = trainer.train(nullptr, {}, {});
  nn::SetQNetwork<float> trained(model.network);
  trained.set_parameters(model.parameters);
  const double after = trainer.validation_gap(trained);
  EXPECT_LT(after, before);
  EXPECT_LT(after, 0.5 * before) << "before " << before << ", after " << after;
  EXPECT_EQ(std::stod(model.training.at("validation_gap")), after);

  DdqnTrainer again(small_plan(6000, 7));
  EXPECT_TRUE(ddqn_model_text(again.train(nullptr, {}, {})) == ddqn_model_text(model)) << "the same seed, another model";
  DdqnTrainer other(small_plan(6000, 8));
  EXPECT_NE(other.train(nullptr, {}, {}).parameters, model.parameters);
}
