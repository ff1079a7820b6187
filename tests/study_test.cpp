// The study tools without running anything: confidence intervals, the sweep's plan and its parsing, the
// scenario generator, the progress bar (on a fake clock) and the monitor chain. The sweep itself, through
// GNU parallel and Slurm, is tested end to end in sweep_test.sh.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "progress.hpp"
#include "study/generator.hpp"
#include "study/statistics.hpp"
#include "study/sweep.hpp"
#include "uavsim/common/errors.hpp"
#include "uavsim/persistence/policy_file.hpp"
#include "uavsim/run/mission.hpp"
#include "uavsim/run/model_world.hpp"
#include "uavsim/run/monitor_chain.hpp"
#include "uavsim/scenario/scenario_reader.hpp"

using namespace uavsim;
namespace fs = std::filesystem;

namespace {

/// The InputError message that `f` raises ("" if none).
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::string kScenario1 = UAVSIM_SOURCE_DIR "/scenarios/paper-scenario1.ini";

}  // namespace

// ---- statistics ---------------------------------------------------------------------------------------

TEST(Statistics, StudentTIntervalMatchesTables) {
  // 1..10: mean 5.5, s = sqrt(55/6); t(0.975, 9) = 2.262157 (any t table).
  const std::vector<double> values{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  const SampleSummary s = summarize(values);
  EXPECT_EQ(s.n, 10);
  EXPECT_DOUBLE_EQ(s.mean, 5.5);
  EXPECT_NEAR(s.stddev, std::sqrt(55.0 / 6.0), 1e-12);
  EXPECT_NEAR(s.ci_half_width, 2.2621571628 * std::sqrt(55.0 / 6.0) / std::sqrt(10.0), 1e-8);
  EXPECT_NEAR(s.ci_low(), 5.5 - s.ci_half_width, 1e-12);
  // Two values: t(0.975, 1) = 12.7062.
  const std::vector<double> two{1.0, 3.0};
  EXPECT_NEAR(summarize(two).ci_half_width, 12.7062047362 * std::sqrt(2.0) / std::sqrt(2.0), 1e-8);
  // 99%: t(0.995, 9) = 3.249836.
  EXPECT_NEAR(summarize(values, 0.99).ci_half_width, 3.2498355416 * std::sqrt(55.0 / 6.0) / std::sqrt(10.0), 1e-8);
}

TEST(Statistics, SmallSamples) {
  const std::vector<double> one{4.0};
  const SampleSummary s = summarize(one);
  EXPECT_EQ(s.n, 1);
  EXPECT_EQ(s.mean, 4.0);
  EXPECT_TRUE(std::isnan(s.ci_half_width));
  EXPECT_EQ(summarize(std::vector<double>{}).n, 0);
  const std::vector<double> same{2.5, 2.5, 2.5};
  EXPECT_EQ(summarize(same).ci_half_width, 0.0);
}

// ---- sweep arguments and plan -------------------------------------------------------------------------

TEST(SweepPlan, SeedLists) {
  EXPECT_EQ(parse_seed_list("1-3,7"), (std::vector<std::uint64_t>{1, 2, 3, 7}));
  EXPECT_EQ(parse_seed_list("5"), (std::vector<std::uint64_t>{5}));
  EXPECT_EQ(parse_seed_list("0-0"), (std::vector<std::uint64_t>{0}));
  EXPECT_NE(error_of([] { parse_seed_list("3-1"); }).find("runs backwards"), std::string::npos);
  EXPECT_NE(error_of([] { parse_seed_list("1,x"); }).find("'x' is not a seed"), std::string::npos);
  EXPECT_NE(error_of([] { parse_seed_list("1-3,2"); }).find("seed 2 is given twice"), std::string::npos);
  EXPECT_NE(error_of([] { parse_seed_list(""); }).find("names no seed"), std::string::npos);
  EXPECT_NE(error_of([] { parse_seed_list("-4"); }).find("is not a seed"), std::string::npos);
}

TEST(SweepPlan, DimensionsAndCases) {
  const SweepDimension d = parse_dimension("revenue.w1=30,300");
  EXPECT_EQ(d.key, "revenue.w1");
  EXPECT_EQ(d.values, (std::vector<std::string>{"30", "300"}));
  EXPECT_NE(error_of([] { parse_dimension("revenue.w1"); }).find("not key=value"), std::string::npos);
  EXPECT_NE(error_of([] { parse_dimension("revenue.w1=1,,2"); }).find("an empty value"), std::string::npos);
  EXPECT_NE(error_of([] { parse_dimension("revenue.w1=1,1"); }).find("given twice"), std::string::npos);

  const SweepCase c = parse_case("DQL1:revenue.w1=30000,training.episodes=10");
  EXPECT_EQ(c.name, "DQL1");
  EXPECT_EQ(c.overrides, (std::vector<std::string>{"revenue.w1=30000", "training.episodes=10"}));
  EXPECT_TRUE(parse_case("paper:").overrides.empty());
  EXPECT_NE(error_of([] { parse_case("revenue.w1=3"); }).find("expected NAME:"), std::string::npos);
}

TEST(SweepPlan, CartesianProductInOrder) {
  SweepSpec spec;
  spec.scenarios = {kScenario1};
  spec.cases = {parse_case("A:revenue.w2=1"), parse_case("B:revenue.w2=2")};
  spec.vary = {parse_dimension("revenue.w1=10,20,30")};
  spec.seeds = {4, 5};
  spec.run_args = {"--training.episodes=10"};
  spec.output_dir = "/tmp/sweep-plan-test";
  spec.uavsim = "/opt/uavsim";
  const std::vector<SweepRun> runs = plan_sweep(spec);
  ASSERT_EQ(runs.size(), 2u * 3u * 2u);
  EXPECT_EQ(runs[0].combination, "A,revenue.w1=10");
  EXPECT_EQ(runs[1].combination, "A,revenue.w1=10");
  EXPECT_EQ(runs[2].combination, "A,revenue.w1=20");
  EXPECT_EQ(runs[11].combination, "B,revenue.w1=30");
  EXPECT_EQ(runs[1].effective_seed, 5u);
  EXPECT_EQ(runs[11].dir, fs::path("/tmp/sweep-plan-test/runs/B,revenue.w1=30/seed-5"));
  EXPECT_EQ(runs[11].args, (std::vector<std::string>{kScenario1, "--training.episodes=10", "--revenue.w2=2",
                                                      "--revenue.w1=30", "--seed=5", "--quiet",
                                                      "--output=/tmp/sweep-plan-test/runs/B,revenue.w1=30/seed-5"}));
  EXPECT_EQ(runs[0].command.rfind("'/opt/uavsim' '", 0), 0u) << runs[0].command;
  std::set<fs::path> dirs;
  for (const SweepRun& run : runs) dirs.insert(run.dir);
  EXPECT_EQ(dirs.size(), runs.size());
  // What the runs' command.txt hold differs with the scenario's content.
  EXPECT_NE(runs[0].spec.find("scenario_fnv1a64 "), std::string::npos);
}

TEST(SweepPlan, WithoutSeedsEachRunHasTheScenariosSeed) {
  SweepSpec spec;
  spec.vary = {parse_dimension("revenue.w3=0.1,1")};
  spec.output_dir = "/tmp/s";
  spec.uavsim = "/opt/uavsim";
  const std::vector<SweepRun> runs = plan_sweep(spec);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].effective_seed, 1u);  // the embedded paper scenario 1
  EXPECT_EQ(runs[0].dir.filename(), "seed-1");
  EXPECT_EQ(plan_sweep(SweepSpec{{}, {}, {}, {}, {}, "/tmp/s", "/opt/uavsim"}).front().combination, "base");
}

TEST(SweepPlan, BadSettingsStopTheSweepBeforeAnythingRuns) {
  SweepSpec spec;
  spec.output_dir = "/tmp/s";
  spec.uavsim = "/opt/uavsim";
  spec.seeds = {1, 2};
  spec.vary = {parse_dimension("uav.speed_mps=5,-1")};
  EXPECT_NE(error_of([&] { plan_sweep(spec); }).find("run uav.speed_mps=-1 seed 1: command line: uav.speed_mps = '-1'"),
            std::string::npos)
      << error_of([&] { plan_sweep(spec); });
  spec.vary = {parse_dimension("uav.wings=2")};
  EXPECT_NE(error_of([&] { plan_sweep(spec); }).find("unrecognised option '--uav.wings=2'"), std::string::npos);

  spec.vary = {parse_dimension("revenue.w1=1,2")};
  spec.run_args = {"--revenue.w1=5"};
  EXPECT_EQ(error_of([&] { plan_sweep(spec); }), "revenue.w1 is set both by --revenue.w1 and by --vary revenue.w1");
  spec.run_args = {"--seed=3"};
  EXPECT_EQ(error_of([&] { plan_sweep(spec); }), "seed is set both by --seed and by --seeds");
  spec.run_args = {"--output=/x"};
  EXPECT_NE(error_of([&] { plan_sweep(spec); }).find("the sweep's own option"), std::string::npos);
  spec.run_args = {"training.episodes=3"};
  EXPECT_NE(error_of([&] { plan_sweep(spec); }).find("take the form --key=value"), std::string::npos);

  spec.run_args = {};
  spec.cases = {parse_case("a/b:revenue.w2=1"), parse_case("a_b:revenue.w2=2")};
  EXPECT_NE(error_of([&] { plan_sweep(spec); }).find("would share the directory runs/a_b,revenue.w1=1"),
            std::string::npos);
}

TEST(SweepPlan, WhatOnlyTheRunsStartWouldRefuseStopsTheSweepToo) {
  // Values the reader accepts but the run refuses when it builds its decision problem or its policies:
  // the combination's first seed names them, after a good combination that must not have hidden them.
  SweepSpec spec;
  spec.output_dir = "/tmp/s";
  spec.uavsim = "/opt/uavsim";
  spec.seeds = {1, 2};
  for (const auto& [setting, expected] : std::vector<std::pair<std::string, std::string>>{
           {"double_q.selector=bogus", "run bad seed 1: command line: double_q.selector = 'bogus': must be one of"},
           {"uav.battery_j=10", "run bad seed 1: command line: uav.battery_j = '10': node-"},
           {"double_q.bogus=1", "run bad seed 1: command line: unrecognised option '--double_q.bogus=1'"}}) {
    spec.cases = {parse_case("good:revenue.w1=30"), parse_case("bad:" + setting)};
    EXPECT_EQ(error_of([&] { plan_sweep(spec); }).rfind(expected, 0), 0u) << error_of([&] { plan_sweep(spec); });
  }
  // A key set in the scenario file is named with its file and line.
  const fs::path file = fs::temp_directory_path() / ("uavsim-sweep-check-" + std::to_string(::getpid()) + ".ini");
  {
    std::ifstream paper(kScenario1);
    std::ofstream(file) << paper.rdbuf() << "\n[double_q]\nselector = bogus\n";
  }
  int line = 0;
  {
    std::ifstream in(file);
    for (std::string text; std::getline(in, text);) ++line;
  }
  spec.cases = {};
  spec.scenarios = {file.string()};
  EXPECT_EQ(error_of([&] { plan_sweep(spec); }).rfind("run base seed 1: " + file.string() + ":" + std::to_string(line) +
                                                          ": double_q.selector = 'bogus'",
                                                      0),
            0u)
      << error_of([&] { plan_sweep(spec); });
  fs::remove(file);
}

TEST(SweepPlan, EachCombinationLoadsItsPolicyFile) {
  // A policy file saved under the embedded scenario's settings: the combination with another w1 is refused
  // by name before anything runs, unless the runs ask for the transfer.
  const fs::path policy = fs::temp_directory_path() / ("uavsim-sweep-policy-" + std::to_string(::getpid()) + ".json");
  {
    const Scenario scenario = parse_command_line({"--policy=double-q"}).scenario;
    const DecisionProblem problem(problem_config(scenario));
    Recorder recorder;
    const RunSettings settings = run_settings(scenario);
    std::vector<PolicyRun> runs = make_policy_runs(settings, problem, recorder);
    save_policies(policy.string(), scenario, runs);
  }
  SweepSpec spec;
  spec.output_dir = "/tmp/s";
  spec.uavsim = "/opt/uavsim";
  spec.seeds = {1, 2};
  spec.vary = {parse_dimension("revenue.w1=30,300")};
  spec.run_args = {"--policy=double-q", "--policy-in=" + policy.string()};
  EXPECT_EQ(error_of([&] { plan_sweep(spec); }),
            "run revenue.w1=300 seed 1: --policy-in=" + policy.string() +
                ": saved with revenue.w1 = 30, this run has revenue.w1 = 300; --policy-in-transfer loads it anyway");
  spec.run_args.push_back("--policy-in-transfer");
  EXPECT_EQ(plan_sweep(spec).size(), 4u);
  fs::remove(policy);
}

TEST(SweepPlan, ResumeRuleAndFailureReport) {
  const fs::path dir = fs::temp_directory_path() / ("uavsim-resume-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  SweepSpec spec;
  spec.output_dir = dir;
  spec.uavsim = "/opt/uavsim";
  spec.vary = {parse_dimension("revenue.w1=1")};
  const SweepRun run = plan_sweep(spec).front();
  EXPECT_FALSE(run_complete(run));
  prepare_run(run);
  for (const char* f : {"episodes.csv", "trajectory.csv"}) std::ofstream(run.dir / f) << "x";
  std::ofstream(run.dir / "summary.json") << "x";
  EXPECT_FALSE(run_complete(run));  // not a summary: a file uavsim did not write
  std::ofstream(run.dir / "summary.json") << R"({"interrupted": true, "runs": []})";
  EXPECT_FALSE(run_complete(run));  // stopped by a signal: to be redone
  std::ofstream(run.dir / "summary.json") << R"({"interrupted": false, "runs": []})";
  EXPECT_TRUE(run_complete(run));
  // Another command (here: another binary) for the same directory is not the same run.
  SweepSpec other = spec;
  other.uavsim = "/opt/other";
  EXPECT_FALSE(run_complete(plan_sweep(other).front()));
  fs::remove(run.dir / "episodes.csv");
  EXPECT_FALSE(run_complete(run));

  prepare_run(run);  // clears the outputs that are left
  EXPECT_FALSE(fs::exists(run.dir / "summary.json"));
  std::ofstream(run.dir / "exit_status") << "2\n";
  std::ofstream(run.dir / "log.txt") << "uavsim: something bad\n";
  const std::string report = failure_report(run);
  EXPECT_NE(report.find("failed with exit status 2"), std::string::npos) << report;
  EXPECT_NE(report.find("command: '/opt/uavsim'"), std::string::npos) << report;
  EXPECT_NE(report.find("| uavsim: something bad"), std::string::npos) << report;
  fs::remove(run.dir / "exit_status");
  EXPECT_NE(failure_report(run).find("did not finish"), std::string::npos);

  const std::string line = job_line(run);
  EXPECT_NE(line.find(">'" + (run.dir / "log.txt").string() + "' 2>&1"), std::string::npos) << line;
  const std::string script = slurm_script(spec, {&run}, {"--partition=short"});
  EXPECT_NE(script.find("#SBATCH --array=1-1\n"), std::string::npos) << script;
  EXPECT_NE(script.find("#SBATCH --partition=short\n"), std::string::npos) << script;
  EXPECT_NE(script.find("  1) " + line + " ;;\n"), std::string::npos) << script;
  fs::remove_all(dir);
}

// ---- the generator ------------------------------------------------------------------------------------

TEST(Generator, DeterministicDistinctCellsAndReadable) {
  GeneratorSpec spec;
  spec.nodes = 30;
  spec.seed = 7;
  const std::string text = generate_scenario(spec);
  EXPECT_EQ(generate_scenario(spec), text);
  spec.seed = 8;
  EXPECT_NE(generate_scenario(spec), text);

  std::istringstream in(text);
  const Scenario scenario = read_scenario(in, "generated");
  EXPECT_EQ(scenario.name, "random-30-seed-7");
  EXPECT_EQ(scenario.seed, 7u);
  ASSERT_EQ(scenario.nodes.size(), 30u);
  std::set<std::pair<double, double>> cells;
  std::set<int> priorities;
  for (const NodeSpec& node : scenario.nodes) {
    EXPECT_TRUE(cells.emplace(node.position_m.x(), node.position_m.y()).second) << "two nodes on one cell";
    EXPECT_EQ(std::fmod(node.position_m.x() - 25.0, 50.0), 0.0);  // cell centres of 50 m cells
    EXPECT_GE(node.position_m.x(), 25.0);
    EXPECT_LE(node.position_m.y(), 275.0);
    priorities.insert(node.priority);
  }
  EXPECT_EQ(priorities, (std::set<int>{1, 2, 3, 4}));  // 30 draws from four levels
}

TEST(Generator, FillsTheWholeGridAndPassesKeysThrough) {
  GeneratorSpec spec;
  spec.nodes = 6;
  spec.cells_x = 3;
  spec.cells_y = 2;
  spec.cell_size_m = 10;
  spec.min_priority = spec.max_priority = 3;
  spec.name = "tiny";
  spec.keys = {"revenue.w1=300", "policy=greedy,optimal", "training.episodes=5", "revenue.w3=1"};
  const std::string text = generate_scenario(spec);
  std::istringstream in(text);
  const Scenario scenario = read_scenario(in, "generated");
  EXPECT_EQ(scenario.revenue.w1, 300.0);
  EXPECT_EQ(scenario.revenue.w3, 1.0);
  EXPECT_EQ(scenario.training.schedule.episodes, 5);
  EXPECT_EQ(scenario.policies, (std::vector<std::string>{"greedy", "optimal"}));
  std::set<std::pair<double, double>> cells;
  for (const NodeSpec& node : scenario.nodes) {
    cells.emplace(node.position_m.x(), node.position_m.y());
    EXPECT_EQ(node.priority, 3);
  }
  EXPECT_EQ(cells, (std::set<std::pair<double, double>>{{5, 5}, {15, 5}, {25, 5}, {5, 15}, {15, 15}, {25, 15}}));
  EXPECT_NE(text.find("[revenue]\nw1 = 300\nw3 = 1\n"), std::string::npos) << text;
}

TEST(Generator, UniformPlacementAnywhereInTheField) {
  GeneratorSpec spec;
  spec.nodes = 200;
  spec.cells_x = spec.cells_y = cells_per_side_for(200);
  spec.placement = Placement::uniform;
  const std::vector<NodeSpec> nodes = generate_nodes(spec);
  EXPECT_EQ(generate_nodes(spec).front().position_m.x(), nodes.front().position_m.x());  // deterministic
  const double side_m = 35 * 50.0;  // ceil(sqrt(1200)) = 35 cells
  int off_centre = 0;
  double min_x = side_m, max_x = 0.0;
  for (const NodeSpec& node : nodes) {
    EXPECT_GE(node.position_m.x(), 0.0);
    EXPECT_LT(node.position_m.x(), side_m);
    EXPECT_GE(node.position_m.y(), 0.0);
    EXPECT_LT(node.position_m.y(), side_m);
    off_centre += std::fmod(node.position_m.x() - 25.0, 50.0) != 0.0;
    min_x = std::min(min_x, node.position_m.x());
    max_x = std::max(max_x, node.position_m.x());
  }
  EXPECT_EQ(off_centre, 200);  // not on the cell centres
  EXPECT_LT(min_x, 0.1 * side_m);  // spread over the field
  EXPECT_GT(max_x, 0.9 * side_m);
  // The text says how it was made, and reads back the same nodes.
  const std::string text = generate_scenario(spec);
  EXPECT_NE(text.find("--placement=uniform"), std::string::npos);
  std::istringstream in(text);
  const Scenario scenario = read_scenario(in, "generated");
  ASSERT_EQ(scenario.nodes.size(), 200u);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    EXPECT_EQ(scenario.nodes[i].position_m.x(), nodes[i].position_m.x());
    EXPECT_EQ(scenario.nodes[i].position_m.y(), nodes[i].position_m.y());
  }
}

TEST(Generator, SamePriorityAndDrawnDataLeaveThePositionsAlone) {
  GeneratorSpec plain;
  plain.nodes = 40;
  plain.cells_x = plain.cells_y = cells_per_side_for(40);
  plain.seed = 7;
  GeneratorSpec mission = plain;
  mission.same_priority_share = 1.0;
  mission.min_priority = 2;
  mission.max_priority = 4;
  set_data_bytes(mission, "1000-3000");
  const std::vector<NodeSpec> a = generate_nodes(plain);
  const std::vector<NodeSpec> b = generate_nodes(mission);
  ASSERT_EQ(a.size(), b.size());
  std::set<int> priorities;
  std::set<double> data;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].position_m.x(), b[i].position_m.x());  // the same seed's positions
    EXPECT_EQ(a[i].position_m.y(), b[i].position_m.y());
    EXPECT_TRUE(a[i].overrides.empty());
    priorities.insert(b[i].priority);
    const double bytes = b[i].overrides.at("data_bytes");
    EXPECT_GE(bytes, 1000.0);
    EXPECT_LE(bytes, 3000.0);
    EXPECT_EQ(bytes, std::floor(bytes));  // whole bytes
    data.insert(bytes);
  }
  ASSERT_EQ(priorities.size(), 1u);  // one priority for all, from 2..4
  EXPECT_GE(*priorities.begin(), 2);
  EXPECT_GT(data.size(), 30u);  // drawn per node, not one value
  // The scenario file carries each node's data as its own key, and the decision problem uploads it.
  mission.keys = {"radio.rate_bps=8000"};
  std::istringstream in(generate_scenario(mission));
  const Scenario scenario = read_scenario(in, "generated");
  ASSERT_EQ(scenario.nodes.size(), b.size());
  const DecisionProblem problem(problem_config(scenario));
  for (std::size_t i = 0; i < b.size(); ++i) {
    const double bytes = b[i].overrides.at("data_bytes");
    EXPECT_EQ(node_params(scenario, static_cast<int>(i)).data.initial_bytes, bytes);
    EXPECT_EQ(scenario.nodes[i].priority, b[i].priority);
    const NodeService& service = problem.config().nodes[i].service;
    EXPECT_EQ(service.initial_bytes, bytes);
    EXPECT_DOUBLE_EQ(service.upload_time_s(service.initial_bytes), bytes * 8.0 / 8000.0);  // by hand: 8 bit a byte
  }
  // A share of the layouts: about that many of 400 seeds have one priority, the others their own (40 draws
  // from 1..4 are all one with chance 4^-39).
  int same = 0;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    GeneratorSpec some = plain;
    some.seed = seed;
    some.same_priority_share = 0.25;
    std::set<int> drawn;
    for (const NodeSpec& node : generate_nodes(some)) drawn.insert(node.priority);
    same += drawn.size() == 1;
  }
  EXPECT_GT(same, 70);  // binomial(400, 0.25): mean 100, sd 8.7
  EXPECT_LT(same, 130);
  EXPECT_EQ(error_of([] {
              GeneratorSpec s;
              s.same_priority_share = 1.5;
              generate_scenario(s);
            }),
            "--same-priority-share=1.5: must be in 0..1");
  EXPECT_EQ(error_of([] {
              GeneratorSpec s;
              set_data_bytes(s, "9-3");
              generate_scenario(s);
            }),
            "--data-bytes=9-3: must be LOW-HIGH with 0 <= LOW <= HIGH <= 1e15");
  EXPECT_EQ(error_of([] {
              GeneratorSpec s;
              set_data_bytes(s, "1e3-x");
            }),
            "--data-bytes=1e3-x: expected LOW-HIGH or one number");
}

TEST(Generator, ThePapersDensityScalesToAThousandNodes) {
  EXPECT_EQ(cells_per_side_for(6), 6);      // the paper's 6 nodes on 6 x 6
  EXPECT_EQ(cells_per_side_for(20), 11);    // 120 cells: 11^2 = 121
  EXPECT_EQ(cells_per_side_for(1000), 78);  // 6000 cells: 77^2 = 5929 < 6000 <= 78^2 = 6084
  GeneratorSpec spec;
  spec.nodes = 1000;
  spec.cells_x = spec.cells_y = 78;
  // A 3.9 km field: its far corner is out of reach of the default battery (18 min of hover) and back.
  EXPECT_NE(error_of([&] {
              std::istringstream in(generate_scenario(spec));
              const DecisionProblem problem(problem_config(read_scenario(in, "generated")));
            }).find("uav.battery_j = '254772': node-"),
            std::string::npos);
  spec.keys = {"uav.battery_j=1e9"};
  std::istringstream in(generate_scenario(spec));
  const Scenario scenario = read_scenario(in, "generated");
  EXPECT_EQ(scenario.nodes.size(), 1000u);
  const DecisionProblem problem(problem_config(scenario));
  EXPECT_EQ(problem.node_count(), 1000);
}

TEST(Generator, BadSpecsNameTheOption) {
  auto error = [](auto change) {
    GeneratorSpec spec;
    change(spec);
    return error_of([&] { generate_scenario(spec); });
  };
  EXPECT_EQ(error([](GeneratorSpec& s) { s.nodes = 40; }), "--nodes=40: more nodes than the 36 cells of the grid");
  EXPECT_EQ(error([](GeneratorSpec& s) { s.nodes = 0; }), "--nodes=0: must be in 1..100000");
  EXPECT_EQ(error([](GeneratorSpec& s) { s.max_priority = 5; }),
            "--priorities=1-5: must be LOW-HIGH with 1 <= LOW <= HIGH <= 4");
  EXPECT_EQ(error([](GeneratorSpec& s) { s.cell_size_m = 0; }), "--cell-size-m=0: must be > 0");
  EXPECT_EQ(error([](GeneratorSpec& s) { s.cells_x = 0; }), "--cells=0x6: each side must be in 1..10000");
  EXPECT_EQ(error([](GeneratorSpec& s) { s.keys = {"revenue.w1=abc"}; }),
            "command line: revenue.w1 = 'abc': not a number");
  EXPECT_NE(error([](GeneratorSpec& s) { s.keys = {"uav.wings=4"}; }).find("unrecognised option '--uav.wings=4'"),
            std::string::npos);
  EXPECT_NE(error([](GeneratorSpec& s) { s.keys = {"seed=4"}; }).find("give the seed with --seed="), std::string::npos);
  EXPECT_NE(error([](GeneratorSpec& s) { s.keys = {"name=a#b"}; }).find("give the name"), std::string::npos);
  EXPECT_NE(error([](GeneratorSpec& s) { s.keys = {"policy=a#b"}; }).find("cannot hold '#'"), std::string::npos);
}

// ---- progress -----------------------------------------------------------------------------------------

namespace {

struct FakeClock {
  double now_s = 100.0;
  ProgressBar::Clock clock() {
    return [this] { return now_s; };
  }
};

int redraws(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\r')); }

}  // namespace

TEST(Progress, RedrawsAtMostTenTimesASecondAndEndsTheLine) {
  FakeClock fake;
  std::ostringstream out;
  {
    ProgressBar bar(out, "sweep", 10000, ProgressBar::Style{}, fake.clock());
    for (int i = 1; i <= 10000; ++i) {
      fake.now_s += 2.0 / 10000;  // two seconds in all
      bar.update(i);
    }
  }
  const std::string text = out.str();
  EXPECT_GE(redraws(text), 19);
  EXPECT_LE(redraws(text), 22);  // 2 s at 10 redraws a second, plus the final line
  EXPECT_EQ(text.back(), '\n');
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1);
  EXPECT_NE(text.find("10000/10000  100%  5000 runs/s  in 0:02"), std::string::npos) << text;
}

TEST(Progress, LineShowsCountRateAndEta) {
  FakeClock fake;
  std::ostringstream out;
  ProgressBar::Style style;
  style.unit = "episodes";
  style.width = 10;
  ProgressBar bar(out, "double-q", 8000, style, fake.clock());
  EXPECT_EQ(bar.line(2000, 1.0), "double-q  [##........]  2000/8000  25%  2000 episodes/s  ETA 0:03");
  EXPECT_EQ(bar.line(4000, 0.25), "double-q  [#####.....]  4000/8000  50%  16.0k episodes/s  ETA 0:00");
  EXPECT_EQ(bar.line(1, 4000.0), "double-q  [..........]  1/8000  0%  0.00 episodes/s  ETA 8887:46:40");
  EXPECT_EQ(bar.line(0, 0.0), "double-q  [..........]  0/8000  0%");
}

TEST(Progress, ShortWorkDrawsNothing) {
  FakeClock fake;
  std::ostringstream out;
  TrainingProgress progress(out, fake.clock());
  for (int i = 1; i <= 8000; ++i) {
    fake.now_s += 0.3 / 8000;  // 0.3 s of training: under the one-second threshold
    progress.on_episode("double-q", i, 8000);
  }
  EXPECT_EQ(out.str(), "");
}

TEST(Progress, LongTrainingDrawsOneBarPerPolicy) {
  FakeClock fake;
  std::ostringstream out;
  TrainingProgress progress(out, fake.clock());
  for (const char* policy : {"q-learning", "double-q"}) {
    for (int i = 1; i <= 1000; ++i) {
      fake.now_s += 3.0 / 1000;
      progress.on_episode(policy, i, 1000);
    }
  }
  const std::string text = out.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2) << text;
  EXPECT_NE(text.find("q-learning  ["), std::string::npos);
  EXPECT_NE(text.find("double-q  [##############################]  1000/1000  100%  334 episodes/s  in 0:03\033[K\n"),
            std::string::npos)
      << text;
  EXPECT_LE(redraws(text), 2 * (20 + 1) + 1);
}

// ---- monitors -----------------------------------------------------------------------------------------

namespace {

class CountingMonitor final : public TrainingMonitor {
 public:
  explicit CountingMonitor(int stop_after = -1) : stop_after_(stop_after) {}
  void on_episode(const std::string&, int done, int) override {
    ++calls;
    last_done = done;
  }
  bool stop_requested() const override { return stop_after_ >= 0 && calls >= stop_after_; }
  int calls = 0;
  int last_done = 0;

 private:
  int stop_after_;
};

}  // namespace

TEST(MonitorChain, EveryMonitorSeesEveryEpisodeAndAnyMayStop) {
  std::ifstream file(kScenario1);
  const Scenario scenario = read_scenario(file, "paper-scenario1.ini", {"training.episodes=500", "policy=double-q"});
  const DecisionProblem problem(problem_config(scenario));

  CountingMonitor watcher;
  CountingMonitor stopper(120);
  FakeClock fake;
  std::ostringstream shown;
  TrainingProgress progress(shown, fake.clock());
  MonitorChain chain;
  chain.add(watcher);
  chain.add(progress);
  chain.add(stopper);

  Recorder recorder;
  const RunSettings settings = run_settings(scenario);
  auto runs = make_policy_runs(settings, problem, recorder);
  ModelWorld world(problem);
  run_policies(settings, problem, runs, world, &chain);
  EXPECT_EQ(watcher.calls, 120);
  EXPECT_EQ(stopper.calls, 120);
  EXPECT_TRUE(recorder.policies().front().interrupted);
  EXPECT_EQ(recorder.policies().front().episodes.size(), 120u);

  MonitorChain empty;
  EXPECT_FALSE(empty.stop_requested());
  empty.on_episode("x", 1, 1);
}
