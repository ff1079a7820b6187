// The scenario reader: the shipped files, overrides, and one error per kind of bad input, each naming
// where it is (file and line, or the command line), the key and the value.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "uavsim/common/errors.hpp"
#include "uavsim/run/mission.hpp"
#include "uavsim/scenario/scenario_reader.hpp"

using namespace uavsim;

namespace {

Scenario read_text(const std::string& text, const std::vector<std::string>& overrides = {}) {
  std::istringstream in(text);
  return read_scenario(in, "test.ini", overrides);
}

/// The InputError message that reading `text` with `overrides` raises ("" if none).
std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    read_text(text, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::string kMinimal = "[nodes]\nnode = 25 25 1\nnode = 75 25 4\n";

}  // namespace

TEST(ScenarioReader, ShippedScenariosReadAsDocumented) {
  for (const char* file : {"paper-scenario1.ini", "paper-scenario2.ini"}) {
    std::ifstream in(std::string(UAVSIM_SOURCE_DIR "/scenarios/") + file);
    const Scenario s = read_scenario(in, file);
    EXPECT_EQ(s.nodes.size(), 6u) << file;
    EXPECT_EQ(s.policies, (std::vector<std::string>{"greedy", "double-q"}));
    EXPECT_EQ(s.training.schedule.episodes, 8000);
    EXPECT_EQ(s.training.schedule.epsilon.hold_episodes, 1000);
    EXPECT_EQ(s.training.schedule.epsilon.zero_episode, 6400);
    EXPECT_EQ(s.revenue.w1, 30.0);
    EXPECT_EQ(s.revenue.w2, 7.5);
    EXPECT_EQ(s.revenue.w3, 0.1);
    // Distinct cell centres of a 6 x 6 grid of 50 m cells, priorities 1..4.
    std::set<std::pair<double, double>> cells;
    for (const NodeSpec& n : s.nodes) {
      EXPECT_EQ(std::fmod(n.position_m.x() - 25.0, 50.0), 0.0);
      EXPECT_EQ(std::fmod(n.position_m.y() - 25.0, 50.0), 0.0);
      EXPECT_LT(n.position_m.x(), 300.0);
      EXPECT_LT(n.position_m.y(), 300.0);
      EXPECT_GE(n.priority, 1);
      EXPECT_LE(n.priority, 4);
      cells.insert({n.position_m.x(), n.position_m.y()});
    }
    EXPECT_EQ(cells.size(), 6u) << file;
  }
}

TEST(ScenarioReader, DefaultsAreThePapers) {
  const Scenario s = read_text(kMinimal);
  EXPECT_EQ(s.uav.speed_mps, 5.0);
  EXPECT_EQ(s.uav.rotor.blade_profile_power_w, 29.4);
  EXPECT_EQ(s.uav.rotor.induced_power_w, 206.5);
  EXPECT_EQ(s.training.learning.alpha, 0.5);
  EXPECT_EQ(s.training.learning.gamma, 0.95);
  EXPECT_EQ(s.node_settings.data_bytes, 0.0);
  EXPECT_EQ(s.policy_options.at("double_q").text("selector"), "random");
}

TEST(ScenarioReader, EmbeddedDefaultIsPaperScenarioOne) {
  std::ifstream in(UAVSIM_SOURCE_DIR "/scenarios/paper-scenario1.ini");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), default_scenario_text());
  const Invocation invocation = parse_command_line({});
  EXPECT_EQ(invocation.scenario.name, "paper-scenario-1");
  EXPECT_EQ(invocation.scenario.policies, (std::vector<std::string>{"greedy", "double-q"}));
}

TEST(ScenarioReader, CommandLineWins) {
  const Scenario s = read_text("seed = 4\n[revenue]\nw1 = 30\n" + kMinimal,
                               {"revenue.w1=30000", "nodes.node=1 2 3", "double_q.selector=alternate"});
  EXPECT_EQ(s.revenue.w1, 30000.0);
  EXPECT_EQ(s.seed, 4u);
  ASSERT_EQ(s.nodes.size(), 1u);  // the command line's node list replaces the file's
  EXPECT_EQ(s.nodes[0].priority, 3);
  EXPECT_EQ(s.policy_options.at("double_q").text("selector"), "alternate");
}

TEST(ScenarioReader, CommentsSectionsAndPositions) {
  const Scenario s = read_text("name = x # trailing comment\n# a comment\n\n[uav]\nstart_m = 10 -5\n" + kMinimal);
  EXPECT_EQ(s.name, "x");
  EXPECT_EQ(s.uav.start_m.x(), 10.0);
  EXPECT_EQ(s.uav.start_m.y(), -5.0);
  EXPECT_EQ(s.nodes[1].position_m.x(), 75.0);
}

TEST(ScenarioReader, ErrorsNameTheLineTheKeyAndTheValue) {
  struct Case {
    std::string text;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"[uav]\nspeed_mps = 0\n" + kMinimal, "test.ini:2: uav.speed_mps = '0': must be > 0"},
      {"[uav]\nspeed_mps = fast\n" + kMinimal, "test.ini:2: uav.speed_mps = 'fast': not a number"},
      {"[uav]\nwings = 4\n" + kMinimal, "test.ini:2: unknown key 'uav.wings'"},
      {"[uav]\nspeed_mps 5\n" + kMinimal, "test.ini:2: malformed line 'speed_mps 5'"},
      {"[uav\nspeed_mps = 5\n" + kMinimal, "test.ini:1: malformed line '[uav'"},
      {"seed = 1\nseed = 2\n" + kMinimal, "test.ini:2: seed is given more than once (first at line 1)"},
      {"[nodes]\nnode = 25 25 5\n", "test.ini:2: nodes.node = '25 25 5': priority must be 1..4"},
      {"[nodes]\nnode = 25 25\n", "test.ini:2: nodes.node = '25 25': expected 'x_m y_m priority [key=value ...]'"},
      {"[nodes]\nnode = 25 25 0\n", "priority must be 1..4"},
      {"[uav]\nspeed_mps = 5\n", "nodes.node = '': the scenario needs at least one node"},
      {"[training]\nalpha = 0\n" + kMinimal, "test.ini:2: training.alpha = '0': must be in (0, 1]"},
      {"[training]\nalpha = 1.5\n" + kMinimal, "training.alpha = '1.5': must be in (0, 1]"},
      {"[training]\ngamma = -0.1\n" + kMinimal, "training.gamma = '-0.1': must be in [0, 1]"},
      {"[training]\ngamma = 1.01\n" + kMinimal, "training.gamma = '1.01': must be in [0, 1]"},
      {"[training]\nepisodes = -1\n" + kMinimal, "training.episodes = '-1': must be in 0..100000000"},
      {"[training]\nepisodes = 2.5\n" + kMinimal, "training.episodes = '2.5': not an integer"},
      {"[training]\nepsilon_hold = 5000\nepsilon_zero = 4000\n" + kMinimal,
       "test.ini:2: training.epsilon_hold = '5000': must be <= training.epsilon_zero (4000)"},
      {"[revenue]\nw2 = inf\n" + kMinimal, "test.ini:2: revenue.w2 = 'inf': must be finite"},
      {"[revenue]\nw3 = nan\n" + kMinimal, "revenue.w3 = 'nan': must be finite"},
      {"policy = greedy,dqn\n" + kMinimal, "test.ini:1: policy = 'greedy,dqn': unknown policy 'dqn': valid policies are"},
      {"[radio]\nrate_bps = 0\n" + kMinimal, "radio.rate_bps = '0': must be > 0"},
      {"[nodes]\ndata_bytes = -1\nnode = 1 1 1\n", "nodes.data_bytes = '-1': must be >= 0"},
      {"[uav]\nstart_m = 0\n" + kMinimal, "uav.start_m = '0': expected 'x y' in metres"},
      {"seed = -3\n" + kMinimal, "seed = '-3': must be in 0.."},
  };
  for (const Case& c : cases) {
    const std::string message = error_of(c.text);
    EXPECT_NE(message.find(c.expected), std::string::npos) << "got: " << message << "\nexpected: " << c.expected;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
  }
}

TEST(ScenarioReader, ProblemsBeyondOneValueNameTheSettingToChange) {
  // Each value is fine alone; together they give legs or uploads of no finite length.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"[nodes]\nnode = 1e308 1e308 1\n", "test.ini:2: nodes.node = 'node-1': the distance from the start to node-1"},
      {"[uav]\nspeed_mps = 1e-310\n[nodes]\nnode = 100 100 1\n", "test.ini:2: uav.speed_mps = '1e-310': the leg from"},
      {"[nodes]\nnode = 1 1 1\ndata_bytes = 1e308\nbuffer_bytes = 1e308\n[radio]\nrate_bps = 1e-300\n",
       "test.ini:3: nodes.data_bytes = 'node-1': its upload would take inf s"},
      {"[uav]\nhover_timeout_s = 1\n[nodes]\nnode = 1 1 1\ndata_bytes = 100000\n",
       "test.ini:2: uav.hover_timeout_s = '1': must be longer than node-1's upload (3.2 s)"},
  };
  for (const auto& [text, expected] : cases) {
    SettingSources sources;
    std::istringstream in(text);
    const Scenario s = read_scenario(in, "test.ini", {}, &sources);
    try {
      const DecisionProblem problem(problem_config(s));
      ADD_FAILURE() << "no error for " << text;
    } catch (const SettingError& e) {
      EXPECT_EQ(sources.describe(e).rfind(expected, 0), 0u) << sources.describe(e);
    }
  }
}

TEST(ScenarioReader, FaultsAndTheHoverTimeout) {
  const Scenario s = read_text(kMinimal + "[uav]\nhover_timeout_s = 12.5\n[faults]\nnode_off = 2 40\nnode_off = 1 0 5\n"
                                          "link_down = 1 10 20\nsilent = 2\n");
  EXPECT_EQ(s.uav.hover_timeout_s, 12.5);
  EXPECT_EQ(read_text(kMinimal).uav.hover_timeout_s, 60.0);
  EXPECT_TRUE(read_text(kMinimal).faults.empty());
  const auto& f = s.faults.faults();
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f[0].kind, FaultKind::node_off);
  EXPECT_EQ(f[0].node, 1);
  EXPECT_EQ(f[0].from_s, 40.0);
  EXPECT_TRUE(std::isinf(f[0].until_s));
  EXPECT_EQ(f[1].until_s, 5.0);
  EXPECT_EQ(f[2].kind, FaultKind::link_down);
  EXPECT_EQ(f[3].kind, FaultKind::silent);
  EXPECT_EQ(f[3].from_s, 0.0);
  // The command line replaces one kind's list and keeps the others.
  const Scenario o = read_text(kMinimal + "[faults]\nnode_off = 2 40\nsilent = 1\n", {"faults.node_off=1 3"});
  ASSERT_EQ(o.faults.faults().size(), 2u);
  EXPECT_TRUE(o.faults.covers(FaultKind::silent, 0, 100.0));
  EXPECT_TRUE(o.faults.covers(FaultKind::node_off, 0, 3.0));
  EXPECT_FALSE(o.faults.covers(FaultKind::node_off, 1, 40.0));

  const std::vector<std::pair<std::string, std::string>> errors = {
      {"[faults]\nnode_off = 3 10\n", "test.ini:5: faults.node_off = '3 10': node 3 is not one of the scenario's nodes 1..2"},
      {"[faults]\nsilent = 0\n", "faults.silent = '0': node 0 is not one of"},
      {"[faults]\nlink_down = 1 -1\n", "faults.link_down = '1 -1': FROM_S must be >= 0"},
      {"[faults]\nlink_down = 1 5 5\n", "faults.link_down = '1 5 5': UNTIL_S must be > FROM_S"},
      {"[faults]\nlink_down = 1 5 6 7\n", "faults.link_down = '1 5 6 7': expected 'NODE [FROM_S [UNTIL_S]]'"},
      {"[faults]\nsilent = x\n", "faults.silent = 'x': not an integer"},
      {"[faults]\nsilent = 1 inf\n", "faults.silent = 'inf': must be finite"},
      {"[uav]\nhover_timeout_s = 0\n", "uav.hover_timeout_s = '0': must be > 0"},
  };
  for (const auto& [text, expected] : errors) {
    const std::string message = error_of(kMinimal + text);
    EXPECT_NE(message.find(expected), std::string::npos) << "got: " << message << "\nexpected: " << expected;
  }
}

TEST(ScenarioReader, CommandLineErrorsSaySo) {
  EXPECT_EQ(error_of(kMinimal, {"uav.speed_mps=-2"}), "command line: uav.speed_mps = '-2': must be > 0");
  EXPECT_NE(error_of(kMinimal, {"uav.wings=2"}).find("command line: unrecognised option '--uav.wings=2'"),
            std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"rev=2"}).find("unrecognised option"), std::string::npos);  // no abbreviations
  EXPECT_EQ(error_of(kMinimal, {"seed=1", "seed=2"}), "command line: --seed is given more than once");
  EXPECT_EQ(error_of(kMinimal, {"seed=1\n2"}), "command line: seed = '1\\n2': not an integer");
}

TEST(ScenarioReader, PolicyOptionsAreCheckedWhenReadWhetherOrNotThePolicyRuns) {
  // Each policy key as its policy declares it (kind, bounds, choices), with the file's line, when the
  // scenario is read: here double-q and ils do not run at all.
  const std::pair<std::string, std::string> bad[] = {
      {"[double_q]\nselector = sometimes\n", "test.ini:3: double_q.selector = 'sometimes': must be one of random, alternate"},
      {"[ils]\niterations = -3\n", "test.ini:3: ils.iterations = '-3': must be in 0..1000000000"},
      {"[ils]\ntime_limit_s = nan\n", "test.ini:3: ils.time_limit_s = 'nan': must be finite"},
      {"[ddqn]\nlearning_rate = abc\n", "test.ini:3: ddqn.learning_rate = 'abc': not a number"},
      {"[ddqn]\nbatch = 0\n", "test.ini:3: ddqn.batch = '0': must be in 1..65536"},
      {"[ddqn]\nsymmetry = sideways\n", "test.ini:3: ddqn.symmetry = 'sideways': must be one of dihedral, mirror, none"}};
  for (const auto& [section, message] : bad) {
    std::istringstream in("policy = greedy\n" + section + kMinimal);
    try {
      read_scenario(in, "test.ini", {});
      ADD_FAILURE() << section << ": no error";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  }
  // A good value reaches the policy, typed.
  std::istringstream good("[ils]\ntime_limit_s = 0.5\n" + kMinimal);
  EXPECT_EQ(read_scenario(good, "test.ini", {}).policy_options.at("ils").real("time_limit_s"), 0.5);
}

TEST(CommandLine, RunOptionsAndSimGridArguments) {
  const Invocation i = parse_command_line({"--output=out/x", "--cfg=network/model:LV08", "--log=uavsim.thres:verbose",
                                           "--revenue.w2=750", "--quiet"});
  EXPECT_EQ(i.options.output_dir, "out/x");
  EXPECT_TRUE(i.options.quiet);
  EXPECT_EQ(i.options.simgrid_args, (std::vector<std::string>{"--cfg=network/model:LV08", "--log=uavsim.thres:verbose"}));
  EXPECT_EQ(i.scenario.revenue.w2, 750.0);
  EXPECT_TRUE(parse_command_line({"--policy=help"}).options.list_policies);
  EXPECT_TRUE(parse_command_line({"--help"}).options.help);
  // Each refusal for its own reason (a throw for any reason would pass an EXPECT_THROW).
  auto error_of_command_line = [](const std::vector<std::string>& args) {
    try {
      parse_command_line(args);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error_of_command_line({"a.ini", "b.ini"}),
            "command line: too many positional options have been specified on the command line");
  EXPECT_EQ(error_of_command_line({"/no/such/file.ini"}), "cannot read scenario file '/no/such/file.ini'");
  // --policy-in-transfer goes with --policy-in, which the command opens (not the parser).
  const Invocation transfer = parse_command_line({"--policy-in=t.json", "--policy-in-transfer"});
  EXPECT_EQ(transfer.options.policy_in, "t.json");
  EXPECT_TRUE(transfer.options.policy_in_transfer);
  EXPECT_FALSE(parse_command_line({"--policy-in=t.json"}).options.policy_in_transfer);
  EXPECT_EQ(error_of_command_line({"--policy-in-transfer"}), "command line: --policy-in-transfer needs --policy-in=FILE");
}

TEST(CommandLine, PlatformPathsAreRelativeToTheScenarioFile) {
  const std::string dir = ::testing::TempDir() + "uavsim-platform-test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/s.ini") << "platform = field.xml\n" << kMinimal;
  EXPECT_EQ(parse_command_line({dir + "/s.ini"}).scenario.platform_file, dir + "/field.xml");
  EXPECT_EQ(parse_command_line({dir + "/s.ini", "--platform=other.xml"}).scenario.platform_file, "other.xml");
}

TEST(CommandLine, PluginLinesAreLoadedRelativeToTheScenarioFileFirst) {
  const std::string dir = ::testing::TempDir() + "uavsim-plugin-lines-test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/s.ini") << "plugin = mine.so\nplugin = /abs/other.so\n" << kMinimal;
  // Without a loader the paths are only recorded.
  EXPECT_EQ(parse_command_line({dir + "/s.ini"}).scenario.plugins,
            (std::vector<std::string>{dir + "/mine.so", "/abs/other.so"}));
  // With one, each is loaded before the file's keys are read; its error names the file and line.
  std::vector<std::string> loaded;
  set_scenario_plugin_loader([&loaded](const std::string& path) {
    loaded.push_back(path);
    if (path == "/abs/other.so") throw InputError("plugin '/abs/other.so': no such file");
  });
  try {
    parse_command_line({dir + "/s.ini", "--seed=2"});
    ADD_FAILURE() << "the loader's error was swallowed";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), dir + "/s.ini:2: plugin '/abs/other.so': no such file");
  }
  set_scenario_plugin_loader({});
  // The command line's pre-pass and the file's own reading both ask; loading twice is the loader's no-op.
  ASSERT_GE(loaded.size(), 2u);
  EXPECT_EQ(loaded[0], dir + "/mine.so");
  EXPECT_EQ(loaded[1], "/abs/other.so");
  EXPECT_EQ(error_of("plugin =\n" + std::string(kMinimal)), "test.ini:1: plugin = '': needs a path: plugin = PATH.so") << "no loader: an empty path is still bad input";
}

TEST(ScenarioReader, NodeLinesOverrideTheNodeDefaults) {
  const Scenario s = read_text("[nodes]\nbattery_j = 500\nnode = 1 1 1 battery_j=100 idle_power_w=0.2\nnode = 2 2 2\n");
  EXPECT_EQ(node_params(s, 0).energy.capacity_j, 100.0);
  EXPECT_EQ(node_params(s, 0).energy.idle_power_w, 0.2);
  EXPECT_EQ(node_params(s, 1).energy.capacity_j, 500.0);
  EXPECT_EQ(node_params(s, 1).energy.idle_power_w, NodeEnergyParams{}.idle_power_w);
  EXPECT_EQ(node_params(s, 0).data.buffer_bytes, 1048576.0);
}

TEST(ScenarioReader, DynamicsKeysAndTheirErrors) {
  const Scenario s = read_text("[mission]\nmode = rounds\nrounds = 7\nlearning = false\npriorities = fixed\n"
                               "[nodes]\npriority_thresholds = 0.9 0.6 0.3\ninitial_j = 100\n" +
                               kMinimal.substr(8));
  EXPECT_EQ(s.mission.mode, Scenario::Mission::Mode::rounds);
  EXPECT_EQ(s.mission.rounds, 7);
  EXPECT_FALSE(s.mission.learning);
  EXPECT_EQ(s.mission.priorities, Scenario::Mission::Priorities::fixed);
  EXPECT_EQ(s.node_settings.priority_thresholds.medium_above, 0.6);
  EXPECT_EQ(node_params(s, 0).energy.initial_charge_j(), 100.0);

  const std::vector<std::pair<std::string, std::string>> cases = {
      {"[nodes]\nnode = 1 1 1 wings=2\n", "'wings=2' is not key=value with a key among data_bytes"},
      {"[nodes]\nnode = 1 1 1 battery_j=-3\n", "nodes.node = '1 1 1 battery_j=-3': battery_j: must be > 0"},
      {"[nodes]\nnode = 1 1 1 battery_j=10 initial_j=20\n", "node-1 would start with more than its battery holds (10 J)"},
      {"[mission]\nmode = forever\n" + kMinimal, "mission.mode = 'forever': must be one of episodes, rounds"},
      {"[mission]\nlearning = yes\n" + kMinimal, "mission.learning = 'yes': must be one of true, false"},
      {"[mission]\nepsilon = 2\n" + kMinimal, "mission.epsilon = '2': must be in [0, 1]"},
      {"[nodes]\npriority_thresholds = 0.2 0.5 0.7\nnode = 1 1 1\n", "must satisfy 1 >= low > medium > high >= 0"},
      {"[uav]\nbattery_j = 0\n" + kMinimal, "uav.battery_j = '0': must be > 0"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string message = error_of(text);
    EXPECT_NE(message.find(expected), std::string::npos) << "got: " << message << "\nexpected: " << expected;
  }
}
