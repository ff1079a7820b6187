// Saving and loading learned tables: a round trip gives identical decisions; a file for another layout or
// another format is refused with a clear error, and so is one saved under other settings (each named),
// unless the load is a transfer, which loads it and lists what differs.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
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
  RunSettings settings;
  DecisionProblem problem;
  Recorder recorder;
  std::vector<PolicyRun> runs;
  explicit Trained(Scenario s)
      : scenario(std::move(s)), settings(run_settings(scenario)), problem(problem_config(scenario)) {
    runs = make_policy_runs(settings, problem, recorder);
  }
  void train() {
    ModelWorld world(problem);
    run_policies(settings, problem, runs, world);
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
    // Every learned row restored, and no other (rows not listed are zeros).
    const std::vector<LearnedTable> saved = original.runs[r].policy->learned();
    const std::vector<LearnedTable> restored = loaded.runs[r].policy->learned();
    ASSERT_EQ(restored.size(), saved.size());
    for (std::size_t t = 0; t < saved.size(); ++t) {
      EXPECT_EQ(restored[t].name, saved[t].name);
      EXPECT_FALSE(saved[t].rows.empty());
      EXPECT_EQ(restored[t].rows, saved[t].rows);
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
  nlohmann::json numeric = nlohmann::json::parse(good);
  numeric["settings"]["revenue.w1"] = 30;  // settings are text, compared as text
  EXPECT_NE(error_for(numeric.dump()).find("malformed: settings: 'revenue.w1' is not text"), std::string::npos)
      << error_for(numeric.dump());
  nlohmann::json no_options = nlohmann::json::parse(good);
  no_options["policies"]["double-q"].erase("options");
  EXPECT_NE(error_for(no_options.dump()).find("malformed: "), std::string::npos) << error_for(no_options.dump());
  try {
    load_policies(temp_file("missing.json"), t.scenario, t.runs);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot read"), std::string::npos);
  }
}

namespace {

/// The InputError message of loading `path` into `t` ("" if it loads).
std::string load_error(const std::string& path, Trained& t, PolicyLoadCheck check = PolicyLoadCheck::strict) {
  try {
    load_policies(path, t.scenario, t.runs, check);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// Every row of every learned table of `runs`, by run and table name.
std::map<std::string, std::map<std::uint64_t, std::vector<double>>> all_rows(std::vector<PolicyRun>& runs) {
  std::map<std::string, std::map<std::uint64_t, std::vector<double>>> rows;
  for (PolicyRun& run : runs) {
    for (const LearnedTable& table : run.policy->learned()) {
      auto& out = rows[run.record->policy + "/" + table.name];
      for (const auto& [key, values] : table.rows) out[key] = values;
    }
  }
  return rows;
}

}  // namespace

TEST(PolicyFile, RecordsTheSettingsThatGiveTheTablesTheirMeaning) {
  Trained t(scenario({"nodes.node=75 175 2 data_bytes=5000", "radio.rate_bps=125000"}, 0));
  const auto settings = policy_file_settings(t.scenario);
  EXPECT_EQ(settings.at("revenue.w1"), "30");
  EXPECT_EQ(settings.at("revenue.w2"), "7.5");
  EXPECT_EQ(settings.at("revenue.w3"), "0.1");
  EXPECT_EQ(settings.at("training.gamma"), "0.95");
  EXPECT_EQ(settings.at("training.alpha"), "0.5");
  EXPECT_EQ(settings.at("uav.speed_mps"), "5");
  EXPECT_EQ(settings.at("uav.hover_timeout_s"), "60");
  for (const char* rotor : {"blade_profile_power_w", "induced_power_w", "tip_speed_mps", "mean_induced_velocity_mps",
                            "fuselage_drag_ratio", "air_density_kgpm3", "rotor_solidity", "rotor_disc_area_m2"}) {
    EXPECT_EQ(settings.count(std::string("uav.") + rotor), 1u) << rotor;
  }
  EXPECT_EQ(settings.at("uav.rotor_disc_area_m2"), "0.181");
  EXPECT_EQ(settings.at("node-1.data_bytes"), "5000");  // the node line replaced every node: one node left
  EXPECT_EQ(settings.at("node-1.generation_bps"), "0");
  EXPECT_EQ(settings.at("node-1.buffer_bytes"), "1048576");
  EXPECT_EQ(settings.at("radio.rate_bps"), "125000");
  EXPECT_EQ(settings.at("radio.latency_s"), "0");
  EXPECT_EQ(settings.count("platform"), 0u);

  // The file holds them, and each learner's own options.
  const nlohmann::json file = nlohmann::json::parse(policy_file_text(t.scenario, t.runs));
  EXPECT_EQ(file.at("version"), 2);
  EXPECT_EQ((file.at("settings").get<std::map<std::string, std::string>>()), settings);
  EXPECT_EQ(file.at("policies").at("double-q").at("options"), nlohmann::json({{"double_q.selector", "random"}}));
  EXPECT_EQ(file.at("policies").at("q-learning").at("options"), nlohmann::json::object());
  EXPECT_FALSE(file.at("policies").contains("greedy"));  // no tables
}

TEST(PolicyFile, APlatformIsRecordedByItsNameAndContent) {
  const std::string dir = temp_file("platform-dir");
  std::filesystem::create_directories(dir);
  const std::string platform = dir + "/field.xml";
  std::filesystem::copy_file(UAVSIM_SOURCE_DIR "/platforms/paper-field.xml", platform,
                             std::filesystem::copy_options::overwrite_existing);
  Trained original(scenario({"platform=" + platform}, 0));
  const auto settings = policy_file_settings(original.scenario);
  EXPECT_EQ(settings.at("platform"), "field.xml");
  EXPECT_EQ(settings.at("platform_fnv1a64").size(), 16u);
  EXPECT_EQ(settings.count("radio.rate_bps"), 0u);  // the platform's routes fix the uplinks, not [radio]
  const std::string path = temp_file("platform.json");
  save_policies(path, original.scenario, original.runs);

  std::ofstream(platform, std::ios::app) << "<!-- edited -->\n";
  Trained edited(scenario({"platform=" + platform}, 0));
  EXPECT_NE(load_error(path, edited).find("saved with platform_fnv1a64 = " + settings.at("platform_fnv1a64") +
                                          ", this run has platform_fnv1a64 = "),
            std::string::npos)
      << load_error(path, edited);
  Trained radio(scenario({}, 0));
  EXPECT_NE(load_error(path, radio).find("saved with platform = field.xml, this run has no platform (and 3 more settings differ)"),
            std::string::npos)
      << load_error(path, radio);
  std::filesystem::remove_all(dir);
}

TEST(PolicyFile, RefusesEachSettingThatDiffersByName) {
  Trained original(scenario({}, 300));
  original.train();
  const std::string path = temp_file("settings.json");
  save_policies(path, original.scenario, original.runs);
  const std::vector<std::pair<std::string, std::string>> cases{
      {"revenue.w1=300", "saved with revenue.w1 = 30, this run has revenue.w1 = 300;"},
      {"revenue.w2=750", "saved with revenue.w2 = 7.5, this run has revenue.w2 = 750;"},
      {"revenue.w3=100", "saved with revenue.w3 = 0.1, this run has revenue.w3 = 100;"},
      {"training.gamma=0.9", "saved with training.gamma = 0.95, this run has training.gamma = 0.9;"},
      {"training.alpha=0.25", "saved with training.alpha = 0.5, this run has training.alpha = 0.25;"},
      {"uav.speed_mps=6", "saved with uav.speed_mps = 5, this run has uav.speed_mps = 6;"},
      {"uav.rotor_disc_area_m2=0.2", "saved with uav.rotor_disc_area_m2 = 0.181, this run has uav.rotor_disc_area_m2 = 0.2;"},
      {"uav.induced_power_w=200", "saved with uav.induced_power_w = 206.5, this run has uav.induced_power_w = 200;"},
      {"uav.hover_timeout_s=30", "saved with uav.hover_timeout_s = 60, this run has uav.hover_timeout_s = 30;"},
      {"nodes.data_bytes=20000",
       "saved with node-1.data_bytes = 0, this run has node-1.data_bytes = 20000 (and 5 more settings differ);"},
      {"nodes.generation_bps=8", "saved with node-1.generation_bps = 0, this run has node-1.generation_bps = 8"},
      {"nodes.buffer_bytes=4096", "saved with node-1.buffer_bytes = 1048576, this run has node-1.buffer_bytes = 4096"},
      {"radio.rate_bps=125000", "saved with radio.rate_bps = 250000, this run has radio.rate_bps = 125000;"},
      {"radio.latency_s=0.01", "saved with radio.latency_s = 0, this run has radio.latency_s = 0.01;"},
      {"double_q.selector=alternate", "saved with double_q.selector = random, this run has double_q.selector = alternate;"},
  };
  for (const auto& [setting, expected] : cases) {
    Trained other(scenario({setting}, 0));
    const std::string error = load_error(path, other);
    EXPECT_NE(error.find("--policy-in=" + path + ": " + expected), std::string::npos) << setting << ": " << error;
    EXPECT_NE(error.find("--policy-in-transfer loads it anyway"), std::string::npos) << error;
    EXPECT_TRUE(all_rows(other.runs).at("double-q/Q_A,Q_B").empty()) << setting << ": a refused file loaded tables";
  }
  // One node's own data: named by its node.
  Trained node3(scenario({"nodes.node=75 175 2", "nodes.node=125 175 2", "nodes.node=25 225 3 data_bytes=20000",
                          "nodes.node=175 225 1", "nodes.node=25 25 4", "nodes.node=225 275 3"},
                         0));
  EXPECT_NE(load_error(path, node3).find("saved with node-3.data_bytes = 0, this run has node-3.data_bytes = 20000;"),
            std::string::npos)
      << load_error(path, node3);
  // The same numbers written otherwise are the same settings.
  Trained same(scenario({"revenue.w1=3e1", "uav.speed_mps=5.000", "double_q.selector=random"}, 0));
  EXPECT_EQ(load_error(path, same), "");
}

TEST(PolicyFile, ATransferLoadsAndListsWhatDiffers) {
  Trained original(scenario({}, 300));
  original.train();
  const std::string path = temp_file("transfer.json");
  save_policies(path, original.scenario, original.runs);
  Trained other(scenario({"revenue.w1=300", "uav.speed_mps=6", "double_q.selector=alternate"}, 0));
  const PolicyLoad load = load_policies(path, other.scenario, other.runs, PolicyLoadCheck::transfer);
  EXPECT_EQ(load.path, path);
  EXPECT_EQ(load.version, 2);
  EXPECT_TRUE(load.transfer);
  EXPECT_TRUE(load.settings_recorded);
  ASSERT_EQ(load.differences.size(), 3u);
  EXPECT_EQ(load.differences[0].key, "double_q.selector");
  EXPECT_EQ(load.differences[0].saved, "random");
  EXPECT_EQ(load.differences[0].run, "alternate");
  EXPECT_EQ(load.differences[1].key, "revenue.w1");
  EXPECT_EQ(load.differences[1].saved, "30");
  EXPECT_EQ(load.differences[1].run, "300");
  EXPECT_EQ(load.differences[2].key, "uav.speed_mps");
  EXPECT_EQ(all_rows(other.runs), all_rows(original.runs));
  EXPECT_FALSE(all_rows(other.runs).at("double-q/Q_A,Q_B").empty());

  // Without differences, a strict load says so too.
  Trained same(scenario({}, 0));
  const PolicyLoad strict = load_policies(path, same.scenario, same.runs);
  EXPECT_FALSE(strict.transfer);
  EXPECT_TRUE(strict.differences.empty());
}

TEST(PolicyFile, AVersionOneFileLoadsOnlyAsATransfer) {
  Trained original(scenario({}, 300));
  original.train();
  // Version 1: the same layout, no settings, each policy's tables right under its name.
  nlohmann::json file = nlohmann::json::parse(policy_file_text(original.scenario, original.runs));
  file["version"] = 1;
  file.erase("settings");
  for (auto& [name, policy] : file["policies"].items()) policy = nlohmann::json(policy["tables"]);
  const std::string path = temp_file("version1.json");
  std::ofstream(path) << file.dump();

  Trained strict(scenario({}, 0));
  EXPECT_NE(load_error(path, strict).find("format version 1 predates the settings check"), std::string::npos)
      << load_error(path, strict);
  EXPECT_TRUE(all_rows(strict.runs).at("double-q/Q_A,Q_B").empty());
  Trained transfer(scenario({}, 0));
  const PolicyLoad load = load_policies(path, transfer.scenario, transfer.runs, PolicyLoadCheck::transfer);
  EXPECT_EQ(load.version, 1);
  EXPECT_FALSE(load.settings_recorded);
  EXPECT_TRUE(load.differences.empty());
  EXPECT_EQ(all_rows(transfer.runs), all_rows(original.runs));
}
