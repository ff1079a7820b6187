// Saving and loading learned tables: a round trip gives identical decisions, and a file for another
// layout or another format is refused with a clear error.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "uavsim/common/errors.hpp"
#include "uavsim/persistence/policy_file.hpp"
#include "uavsim/run/model_world.hpp"
#include "uavsim/scenario/scenario_reader.hpp"

using namespace uavsim;

namespace {

Scenario scenario(const std::vector<std::string>& overrides = {}, int episodes = 3000) {
  std::ifstream file(UAVSIM_SOURCE_DIR "/scenarios/paper-scenario2.ini");
  std::vector<std::string> all{"policy=double-q,q-learning,greedy", "training.episodes=" + std::to_string(episodes),
                               "training.epsilon_hold=0", "training.epsilon_zero=2500"};
  all.insert(all.end(), overrides.begin(), overrides.end());
  return read_scenario(file, "paper-scenario2.ini", all);
}

struct Trained {
  Scenario scenario;
  DecisionProblem problem;
  Recorder recorder;
  std::vector<PolicyRun> runs;
  explicit Trained(Scenario s) : scenario(std::move(s)), problem(problem_config(scenario)) {
    runs = make_policy_runs(scenario, problem, recorder);
  }
  void train() {
    ModelWorld world(problem);
    run_policies(scenario, problem, runs, world);
  }
};

std::string temp_file(const std::string& name) { return ::testing::TempDir() + "uavsim-" + name; }

/// Every decision the policy takes, greedily, from every state its tables hold.
std::vector<int> decisions_on_every_state(PolicyRun& run, const DecisionProblem& problem) {
  std::vector<int> decisions;
  run.policy->begin_episode(EpisodeContext{0, 0.0, false});
  // Walk every state reachable from the start (all subsets, every location) with fixed priorities.
  const int n = problem.node_count();
  for (std::uint64_t served = 0; served < (std::uint64_t{1} << n) - 1; ++served) {
    for (int location = 0; location <= n; ++location) {
      if (location == 0 ? served != 0 : !((served >> (location - 1)) & 1u)) continue;
      State s = problem.initial_state();
      for (int node = 0; node < n; ++node) {
        if ((served >> node) & 1u) s = problem.next_state(s, node);
      }
      s = problem.initial_state(std::vector<int>(s.priority.begin(), s.priority.begin() + n), location);
      decisions.push_back(run.policy->choose(s));
    }
  }
  return decisions;
}

}  // namespace

TEST(PolicyFile, RoundTripGivesIdenticalDecisions) {
  Trained original(scenario());
  original.train();
  const std::string path = temp_file("roundtrip.json");
  save_policies(path, original.scenario, original.runs);

  Trained loaded(scenario({}, 0));
  load_policies(path, loaded.scenario, loaded.runs);
  for (std::size_t r = 0; r < 2; ++r) {  // the two learners
    EXPECT_EQ(decisions_on_every_state(loaded.runs[r], loaded.problem),
              decisions_on_every_state(original.runs[r], original.problem))
        << original.runs[r].record->policy;
    for (const auto& [name, table] : original.runs[r].policy->learned_tables()) {
      const auto other = loaded.runs[r].policy->learned_tables();
      const QTable* copy = nullptr;
      for (const auto& [other_name, other_table] : other) {
        if (other_name == name) copy = other_table;
      }
      ASSERT_NE(copy, nullptr);
      table->for_each_row([&](std::uint64_t key, const double* values) {
        const double* restored = copy->find(key);
        for (int a = 0; a < table->width(); ++a) EXPECT_EQ(restored ? restored[a] : 0.0, values[a]);
      });
    }
  }
  // Saving what was loaded gives the same file.
  EXPECT_EQ(policy_file_text(loaded.scenario, loaded.runs), policy_file_text(original.scenario, original.runs));

  // The loaded policy's evaluation is the trained one's.
  loaded.train();
  EXPECT_EQ(loaded.recorder.policies()[0].evaluation.order, original.recorder.policies()[0].evaluation.order);
}

TEST(PolicyFile, RefusesAnotherLayout) {
  Trained original(scenario());
  const std::string path = temp_file("layout.json");
  save_policies(path, original.scenario, original.runs);
  Trained moved(scenario({"uav.start_m=10 0"}));
  try {
    load_policies(path, moved.scenario, moved.runs);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("saved for another layout"), std::string::npos) << e.what();
  }
  // Other priorities are the same layout: accepted.
  Trained reprioritised(scenario({"nodes.node=75 175 4", "nodes.node=125 175 4", "nodes.node=25 225 4",
                                  "nodes.node=175 225 4", "nodes.node=25 25 4", "nodes.node=225 275 4"}));
  EXPECT_NO_THROW(load_policies(path, reprioritised.scenario, reprioritised.runs));
}

TEST(PolicyFile, RefusesBadFiles) {
  Trained t(scenario());
  auto error_for = [&](const std::string& text) {
    const std::string path = temp_file("bad.json");
    std::ofstream(path) << text;
    try {
      load_policies(path, t.scenario, t.runs);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_for("not json").find("not JSON"), std::string::npos);
  EXPECT_NE(error_for("{\"format\": \"other\"}").find("not a uavsim policy file"), std::string::npos);
  EXPECT_NE(error_for("{\"format\": \"uavsim-policy\", \"version\": 99}").find("format version 99"), std::string::npos);
  const std::string good = policy_file_text(t.scenario, t.runs);
  std::string no_q = good;
  no_q.replace(no_q.find("\"q-learning\""), 12, "\"q-learnin2\"");
  EXPECT_NE(error_for(no_q).find("holds no tables for policy 'q-learning'"), std::string::npos);
  try {
    load_policies(temp_file("missing.json"), t.scenario, t.runs);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot read"), std::string::npos);
  }
}
