// Whole-simulation tests: SimGrid actors against the analytic model. One engine per process, and ctest
// runs every test in its own process (gtest_discover_tests).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "uavsim/common/errors.hpp"
#include "uavsim/model/radio.hpp"
#include "uavsim/run/mission.hpp"
#include "uavsim/run/model_world.hpp"
#include "uavsim/scenario/scenario_reader.hpp"
#include "uavsim/sim/simulation.hpp"

#include <simgrid/s4u/Engine.hpp>

#include <cstdio>
#include <random>

using namespace uavsim;

namespace {

Scenario paper_scenario(const std::vector<std::string>& overrides) {
  std::ifstream file(UAVSIM_SOURCE_DIR "/scenarios/paper-scenario1.ini");
  return read_scenario(file, "paper-scenario1.ini", overrides);
}

/// The same scenario run in the engine-free model world, its clock starting at `clock_s`.
Recorder run_in_model(const Scenario& scenario, const DecisionProblem& problem, double clock_s = 0.0) {
  Recorder recorder;
  const RunSettings settings = run_settings(scenario);
  auto runs = make_policy_runs(settings, problem, recorder);
  ModelWorld world(problem, &scenario.faults);
  world.wait_s(clock_s);
  run_policies(settings, problem, runs, world);
  return recorder;
}

double close_tolerance = 1e-9;  // relative: expect_same_records_within() sets it for its comparisons

void expect_close(double simulated, double model, const std::string& what) {
  EXPECT_NEAR(simulated, model, close_tolerance * std::max(1.0, std::abs(model))) << what;
}

void expect_same_records_within(const Recorder& simulated, const Recorder& model, double tolerance);

void expect_same_records(const Recorder& simulated, const Recorder& model) { expect_same_records_within(simulated, model, 1e-9); }

void expect_same_records_within(const Recorder& simulated, const Recorder& model, double tolerance) {
  struct Scope {  // the comparisons below at `tolerance`, back to the default however this returns
    double saved = close_tolerance;
    ~Scope() { close_tolerance = saved; }
  } scope;
  close_tolerance = tolerance;
  ASSERT_EQ(simulated.policies().size(), model.policies().size());
  for (std::size_t p = 0; p < model.policies().size(); ++p) {
    const PolicyRecord& s = simulated.policies()[p];
    const PolicyRecord& m = model.policies()[p];
    ASSERT_EQ(s.episodes.size(), m.episodes.size()) << m.policy;
    for (std::size_t e = 0; e < m.episodes.size(); ++e) {
      expect_close(s.episodes[e].totals.revenue, m.episodes[e].totals.revenue, m.policy + " episode revenue");
      expect_close(s.episodes[e].totals.energy_j, m.episodes[e].totals.energy_j, m.policy + " episode energy");
      EXPECT_EQ(s.episodes[e].totals.failures, m.episodes[e].totals.failures) << m.policy << " episode " << e + 1;
    }
    EXPECT_EQ(s.orders, m.orders) << m.policy;
    EXPECT_EQ(s.evaluation.order, m.evaluation.order) << m.policy;
    ASSERT_EQ(s.evaluation.legs.size(), m.evaluation.legs.size());
    for (std::size_t l = 0; l < m.evaluation.legs.size(); ++l) {
      const LegRecord& sl = s.evaluation.legs[l];
      const LegRecord& ml = m.evaluation.legs[l];
      expect_close(sl.depart_s, ml.depart_s, m.policy + " depart");
      expect_close(sl.arrive_s, ml.arrive_s, m.policy + " arrive");
      expect_close(sl.service_end_s, ml.service_end_s, m.policy + " service end");
      expect_close(sl.energy_j, ml.energy_j, m.policy + " leg energy");
      expect_close(sl.revenue, ml.revenue, m.policy + " leg revenue");
      EXPECT_EQ(sl.failure, ml.failure) << m.policy << " leg " << ml.leg;
    }
    const EpisodeTotals& st = s.evaluation.totals;
    const EpisodeTotals& mt = m.evaluation.totals;
    expect_close(st.revenue, mt.revenue, m.policy + " revenue");
    expect_close(st.discounted_return, mt.discounted_return, m.policy + " discounted return");
    expect_close(st.energy_j, mt.energy_j, m.policy + " energy");
    expect_close(st.distance_m, mt.distance_m, m.policy + " distance");
    expect_close(st.duration_s, mt.duration_s, m.policy + " duration");
  }
}

}  // namespace

// The two engines agree (the simulation's measured clock and the model world's analytic legs). They share
// the cost code (P(V), eq. 5), so a mistake in it would pass these; tests/hand_values_test.cpp (ByHand.*)
// holds each engine to numbers worked out from the paper's formulas instead.
TEST(Simulation, ZeroDataEqualsTheAnalyticModel) {
  const Scenario scenario = paper_scenario({"policy=greedy,optimal,double-q,q-learning,random", "training.episodes=1500",
                                            "training.epsilon_hold=200", "training.epsilon_zero=1200"});
  Simulation simulation(scenario, {});
  const Recorder simulated = simulation.run();
  expect_same_records(simulated, run_in_model(scenario, simulation.problem()));
  // The paper's negligible service time: no hover at all.
  for (const LegRecord& leg : simulated.policies()[0].evaluation.legs) EXPECT_EQ(leg.service_end_s, leg.arrive_s);
}

TEST(Simulation, RunAgainStartsOverAndRepeatsTheFirstRun) {
  const Scenario scenario = paper_scenario({"policy=greedy,double-q,q-learning", "training.episodes=400",
                                            "training.epsilon_hold=50", "training.epsilon_zero=300"});
  Simulation simulation(scenario, {});
  const Recorder first = simulation.run();
  const Recorder second = simulation.run();  // fresh policies and records, not more training of the same
  ASSERT_EQ(second.policies().size(), 3u);
  for (const PolicyRecord& record : second.policies()) {
    EXPECT_EQ(record.episodes.size(), record.policy == "greedy" ? 0u : 400u) << record.policy;
  }
  expect_same_records(second, first);
}

TEST(Simulation, HoverLastsTheUploadExactly) {
  const double bytes = 12345.0;
  const Scenario scenario = paper_scenario({"policy=greedy,double-q", "training.episodes=300", "training.epsilon_hold=100",
                                            "training.epsilon_zero=250", "nodes.data_bytes=12345",
                                            "radio.rate_bps=250000", "radio.latency_s=0.0123"});
  Simulation simulation(scenario, {});
  const double expected_s = bytes * 8.0 / 250000.0 + 0.0123;
  for (int i = 0; i < simulation.problem().node_count(); ++i) {
    EXPECT_DOUBLE_EQ(simulation.problem().service_time_s(simulation.problem().initial_state(), i, 0.0), expected_s);
  }
  const Recorder simulated = simulation.run();
  for (const PolicyRecord& record : simulated.policies()) {
    for (const LegRecord& leg : record.evaluation.legs) {
      EXPECT_NEAR(leg.service_end_s - leg.arrive_s, expected_s, 1e-9) << record.policy << " leg " << leg.leg;
    }
  }
  expect_same_records(simulated, run_in_model(scenario, simulation.problem()));
}

// Bit for bit, not within a tolerance: the model world measures each flight, swap and hover as a
// difference of its clock, as the simulation measures them with SimGrid's, so the two round alike
// (with d itself instead, 9283 of this test's comparisons failed). Layouts drawn here,
// with data to upload, battery swaps, and training episodes that carry the clock far from 0.
TEST(Simulation, BothWorldsAgreeBitForBitOnGeneratedLayouts) {
  std::mt19937_64 random(20261222);
  std::uniform_real_distribution<double> coordinate_m(0.0, 300.0);
  std::uniform_int_distribution<int> priority(1, 4);
  int with_swaps = 0;
  for (int layout = 0; layout < 24; ++layout) {
    std::vector<std::string> overrides = {"policy=greedy,double-q,q-learning", "training.episodes=60",
                                          "training.epsilon_hold=10", "training.epsilon_zero=50",
                                          "nodes.data_bytes=" + std::to_string(1000 * (1 + layout % 7)) + ".5",
                                          "radio.latency_s=0.0037"};
    if (layout % 3 == 0) overrides.insert(overrides.end(), {"uav.battery_j=50000", "uav.hover_timeout_s=5"});  // swaps
    for (int i = 0; i < 10; ++i) {
      char node[96];
      std::snprintf(node, sizeof node, "nodes.node=%.17g %.17g %d", coordinate_m(random), coordinate_m(random),
                    priority(random));
      overrides.emplace_back(node);
    }
    const Scenario scenario = paper_scenario(overrides);
    Simulation simulation(scenario, {});
    // SimGrid's engine lives as long as the process (docs/module.md), its clock where the last test left it:
    // the model world starts there too, for the clock differences to round alike.
    const double start_s = simgrid::s4u::Engine::get_clock();
    const Recorder simulated = simulation.run();
    for (const LegRecord& leg : simulated.policies()[0].evaluation.legs) with_swaps += leg.battery_swaps;
    SCOPED_TRACE("layout " + std::to_string(layout));
    expect_same_records_within(simulated, run_in_model(scenario, simulation.problem(), start_s), 0.0);
  }
  EXPECT_GT(with_swaps, 0);  // the swaps' flights home and ground times were measured too
}

TEST(Simulation, NodesReportTheirDrainingBatteries) {
  const Scenario scenario = paper_scenario({"policy=greedy", "nodes.data_bytes=50000", "nodes.battery_j=100",
                                            "nodes.idle_power_w=0.5", "nodes.tx_power_w=2"});
  Simulation simulation(scenario, {});
  const Recorder simulated = simulation.run();
  for (const LegRecord& leg : simulated.policies()[0].evaluation.legs) {
    // Idle since the round started, until its upload starts on the UAV's arrival.
    EXPECT_NEAR(leg.reported_residual_j, 100.0 - 0.5 * leg.arrive_s, 1e-9) << "leg " << leg.leg;
  }
}

TEST(Simulation, PlatformFileGivesTheRoutesServiceTimes) {
  const Scenario scenario =
      paper_scenario({"policy=greedy", "platform=" UAVSIM_SOURCE_DIR "/platforms/paper-field.xml", "nodes.data_bytes=1000"});
  Simulation simulation(scenario, {});
  for (int i = 0; i < simulation.problem().node_count(); ++i) {
    EXPECT_DOUBLE_EQ(simulation.problem().service_time_s(simulation.problem().initial_state(), i, 0.0),
                     upload_time_s(1000.0, 250000.0, 0.0));
  }
  const Recorder simulated = simulation.run();
  expect_same_records(simulated, run_in_model(scenario, simulation.problem()));
}

TEST(Simulation, PlatformWithoutTheNodeHostsIsAnInputError) {
  const Scenario scenario = paper_scenario({"nodes.node=1 1 1", "nodes.node=2 2 2", "nodes.node=3 3 3", "nodes.node=4 4 4",
                                            "nodes.node=5 5 4", "nodes.node=6 6 1", "nodes.node=7 7 1",
                                            "platform=" UAVSIM_SOURCE_DIR "/platforms/paper-field.xml"});
  try {
    Simulation simulation(scenario, {});
    FAIL() << "no error";
  } catch (const SettingError& e) {
    EXPECT_EQ(e.key(), "platform");
    EXPECT_NE(std::string(e.what()).find("node-7"), std::string::npos);
  }
}

TEST(Simulation, UserConfigurationWinsOverTheDefaults) {
  // LV08 scales bandwidth and latency: the upload no longer takes bytes * 8 / rate + latency.
  const Scenario scenario = paper_scenario({"policy=greedy", "nodes.data_bytes=10000", "radio.latency_s=0.01"});
  Simulation simulation(scenario, {"--cfg=network/model:LV08"});
  const Recorder simulated = simulation.run();
  const LegRecord& leg = simulated.policies()[0].evaluation.legs[0];
  EXPECT_GT(leg.service_end_s - leg.arrive_s, upload_time_s(10000.0, 250000.0, 0.01) + 0.05);
}

TEST(Simulation, EngineModelTrainsOffTheEngineThenEvaluatesInIt) {
  const Scenario scenario = paper_scenario({"policy=greedy,double-q,q-learning", "training.engine=model"});
  ASSERT_EQ(scenario.training.engine, TrainingEngine::model);
  Simulation simulation(scenario, {});
  const Recorder simulated = simulation.run();
  // Training in the model world, then the evaluation round in the simulation: the same records as
  // training and evaluating in the model world alone (zero data: the simulation equals the model).
  const Recorder model = run_in_model(scenario, simulation.problem());
  expect_same_records(simulated, model);
  double evaluated_s = 0.0;
  for (const PolicyRecord& record : simulated.policies()) {
    EXPECT_EQ(record.training_engine, TrainingEngine::model) << record.policy;
    evaluated_s += record.evaluation.totals.duration_s;
  }
  EXPECT_EQ(simulated.policies()[1].episodes.size(), 8000u);
  // The simulated clock ran for the evaluation rounds only: the 8000 training episodes took no simulated time.
  EXPECT_NEAR(simgrid::s4u::Engine::get_clock(), evaluated_s, 1e-6);
}

// ---- injected faults: each kind in the simulation, against the model world's prediction ----------------

namespace {

// Paper scenario 1 with uploads of 3.2 s (100 kB at 250 kbit/s), greedy and a briefly trained double-q.
// `more` wins over these.
std::vector<std::string> fault_overrides(const std::vector<std::string>& more) {
  std::vector<std::string> o;
  for (std::string base : {"policy=greedy,double-q", "training.episodes=300", "training.epsilon_hold=50",
                           "training.epsilon_zero=250", "nodes.data_bytes=100000", "nodes.battery_j=1000",
                           "nodes.idle_power_w=0.5", "nodes.tx_power_w=2"}) {
    const std::string key = base.substr(0, base.find('='));
    const bool replaced = std::any_of(more.begin(), more.end(), [&](const std::string& m) { return m.rfind(key + "=", 0) == 0; });
    if (!replaced) o.push_back(base);
  }
  o.insert(o.end(), more.begin(), more.end());
  return o;
}

/// Greedy's evaluation legs in the model world, faults included: where to aim the next fault.
std::vector<LegRecord> greedy_legs(const std::vector<std::string>& overrides) {
  Scenario scenario = paper_scenario(fault_overrides(overrides));
  scenario.policies = {"greedy"};
  const DecisionProblem problem(problem_config(scenario));
  return run_in_model(scenario, problem).policies()[0].evaluation.legs;
}

std::string seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", s);
  return text;
}

std::string fault(int node, double from_s, double until_s = INFINITY) {
  std::string text = std::to_string(node + 1) + " " + seconds(from_s);
  if (std::isfinite(until_s)) text += " " + seconds(until_s);
  return text;
}

/// Runs the scenario in the simulation, checks it against the model world, returns greedy's legs.
std::vector<LegRecord> simulate(const std::vector<std::string>& overrides) {
  const Scenario scenario = paper_scenario(fault_overrides(overrides));
  Simulation simulation(scenario, {});
  const Recorder simulated = simulation.run();
  expect_same_records(simulated, run_in_model(scenario, simulation.problem()));
  return simulated.policies()[0].evaluation.legs;
}

}  // namespace

TEST(Faults, NodeOffDuringItsUploadFailsThere) {
  const LegRecord third = greedy_legs({})[2];
  const std::vector<LegRecord> legs = simulate({"faults.node_off=" + fault(third.node, third.arrive_s + 1.0)});
  ASSERT_EQ(legs.size(), 6u);
  EXPECT_EQ(legs[2].node, third.node);
  EXPECT_EQ(legs[2].failure, ServiceFailure::node_off);
  EXPECT_NEAR(legs[2].service_end_s - legs[2].arrive_s, 1.0, 1e-9);
  EXPECT_TRUE(std::isnan(legs[2].reported_residual_j));
  for (int i : {0, 1, 3, 4, 5}) EXPECT_EQ(legs[i].failure, ServiceFailure::none) << "leg " << i + 1;
  // The UAV went on at once: the next leg departs when it gave up.
  EXPECT_NEAR(legs[3].depart_s, third.arrive_s + 1.0, 1e-9);
}

TEST(Faults, NodeBackOnUploadsWhileTheUavHovers) {
  // The second node visited is off from 10 s until 2 s after the UAV arrives: its new actor answers the
  // pending request. The fourth is off for the whole episode: nobody answers, the UAV times out.
  const LegRecord second = greedy_legs({})[1];
  const std::string back_on = "faults.node_off=" + fault(second.node, 10.0, second.arrive_s + 2.0);
  const LegRecord fourth = greedy_legs({back_on})[3];
  const std::vector<LegRecord> legs =
      simulate({back_on, "faults.node_off=" + fault(fourth.node, 0.0), "uav.hover_timeout_s=30"});
  EXPECT_EQ(legs[1].failure, ServiceFailure::none);
  EXPECT_NEAR(legs[1].service_end_s - legs[1].arrive_s, 2.0 + 3.2, 1e-9);
  // Powered off, the battery drew nothing: idle from 0 to 10 s, off, then uploading from the restart on.
  EXPECT_NEAR(legs[1].reported_residual_j, 1000.0 - 0.5 * 10.0, 1e-9);
  EXPECT_EQ(legs[3].failure, ServiceFailure::timeout);
  EXPECT_NEAR(legs[3].service_end_s - legs[3].arrive_s, 30.0, 1e-9);
}

TEST(Faults, LinkDownFailsTheUploadAndRecovers) {
  // Leg 2's link is down when the UAV arrives (fails at once), leg 4's goes down during the upload,
  // leg 5's was down but is back before the UAV arrives.
  const LegRecord second = greedy_legs({})[1];
  std::vector<std::string> overrides{"faults.link_down=" + fault(second.node, 0.0, second.arrive_s + 0.5)};
  const LegRecord fourth = greedy_legs(overrides)[3];
  overrides.push_back("faults.link_down=" + fault(fourth.node, fourth.arrive_s + 1.5));
  const LegRecord fifth = greedy_legs(overrides)[4];
  overrides.push_back("faults.link_down=" + fault(fifth.node, 0.0, fifth.arrive_s - 1.0));
  const std::vector<LegRecord> legs = simulate(overrides);
  EXPECT_EQ(legs[1].failure, ServiceFailure::link_down);
  EXPECT_NEAR(legs[1].service_end_s, legs[1].arrive_s, 1e-9);
  EXPECT_EQ(legs[3].failure, ServiceFailure::link_down);
  EXPECT_NEAR(legs[3].service_end_s - legs[3].arrive_s, 1.5, 1e-9);
  EXPECT_EQ(legs[4].failure, ServiceFailure::none);
  EXPECT_NEAR(legs[4].service_end_s - legs[4].arrive_s, 3.2, 1e-9);
}

TEST(Faults, SilentNodeTimesOutAndNoLateUploadReachesALaterVisit) {
  // The first node never answers; the third answers 2 s after the UAV arrives; the fifth answers 1 s after
  // the UAV gave up: it must not upload then (the request was withdrawn), nor into a later visit (each
  // report names its visit, and the simulation would fail on a stale one). Double-q's training episodes
  // visit these nodes at every time of the episode, and match the model world.
  const std::vector<std::string> timeout{"uav.hover_timeout_s=7.5"};
  const LegRecord first = greedy_legs(timeout)[0];
  std::vector<std::string> overrides = timeout;
  overrides.push_back("faults.silent=" + fault(first.node, 0.0));
  const LegRecord third = greedy_legs(overrides)[2];
  overrides.push_back("faults.silent=" + fault(third.node, 0.0, third.arrive_s + 2.0));
  const LegRecord fifth = greedy_legs(overrides)[4];
  overrides.push_back("faults.silent=" + fault(fifth.node, 0.0, fifth.arrive_s + 7.5 + 1.0));
  const std::vector<LegRecord> legs = simulate(overrides);
  EXPECT_EQ(legs[0].failure, ServiceFailure::timeout);
  EXPECT_NEAR(legs[0].service_end_s - legs[0].arrive_s, 7.5, 1e-9);
  EXPECT_EQ(legs[2].failure, ServiceFailure::none);
  EXPECT_NEAR(legs[2].service_end_s - legs[2].arrive_s, 2.0 + 3.2, 1e-9);
  EXPECT_EQ(legs[4].failure, ServiceFailure::timeout);
  EXPECT_EQ(legs[5].failure, ServiceFailure::none);
}

TEST(Faults, WithoutDataEveryFaultStillCounts) {
  // The paper's negligible service time: an upload takes no time, so only a node off or silent when the
  // UAV arrives, or a link down then, can fail it.
  const std::vector<std::string> zero{"nodes.data_bytes=0", "uav.hover_timeout_s=5"};
  const std::vector<LegRecord> nominal = greedy_legs(zero);
  std::vector<std::string> overrides = zero;
  overrides.push_back("faults.node_off=" + fault(nominal[1].node, nominal[1].arrive_s - 1.0));
  overrides.push_back("faults.link_down=" + fault(nominal[3].node, 0.0));
  const std::vector<LegRecord> legs = simulate(overrides);
  EXPECT_EQ(legs[1].failure, ServiceFailure::timeout);
  EXPECT_EQ(legs[3].failure, ServiceFailure::link_down);
  int failed = 0;
  for (const LegRecord& leg : legs) failed += leg.failure != ServiceFailure::none;
  EXPECT_EQ(failed, 2);
}

TEST(Faults, OnAPlatformFileTheNodesRouteGoesDown) {
  // With platforms/paper-field.xml, node i's link is radio-i of the file: down during the second upload.
  const std::string platform = "platform=" UAVSIM_SOURCE_DIR "/platforms/paper-field.xml";
  const LegRecord second = greedy_legs({})[1];
  const std::vector<LegRecord> legs =
      simulate({platform, "faults.link_down=" + fault(second.node, second.arrive_s + 2.0, second.arrive_s + 30.0)});
  EXPECT_EQ(legs[1].failure, ServiceFailure::link_down);
  EXPECT_NEAR(legs[1].service_end_s - legs[1].arrive_s, 2.0, 1e-9);
}

TEST(Faults, TheModelEngineTrainsWithTheSameFaults) {
  // [training] engine = model: learners train in the model world, which meets the scenario's faults as the
  // simulation does; the evaluation round in the simulation then matches the model world's.
  const LegRecord second = greedy_legs({})[1];
  const std::vector<LegRecord> legs = simulate({"training.engine=model", "faults.silent=" + fault(second.node, 0.0),
                                                "faults.node_off=" + fault(second.node == 0 ? 1 : 0, 20.0)});
  int failed = 0;
  for (const LegRecord& leg : legs) failed += leg.failure != ServiceFailure::none;
  EXPECT_GE(failed, 1);
}

// The random channel (model/random_channel.hpp) in SimGrid: the node's link changes bandwidth block by block
// and SimGrid carries the flow across the changes; the model world draws the same channel for the same
// uploads and walks the same blocks. Both must give the same episodes (to SimGrid's rounding), with faults.
Scenario random_channel_scenario(const std::vector<std::string>& extra) {
  std::vector<std::string> overrides{"policy=greedy,double-q", "training.episodes=60", "training.epsilon_hold=10",
                                     "training.epsilon_zero=50", "nodes.data_bytes=300000", "radio.model=a2g",
                                     "radio.environment=high-rise", "radio.los=random", "radio.shadowing_db=6",
                                     "radio.fading=rician", "radio.coherence_s=0.01", "radio.bandwidth_hz=200000",
                                     "radio.latency_s=0.003"};
  for (const std::string& e : extra) {  // an extra key replaces the base one
    const std::string key = e.substr(0, e.find('='));
    std::erase_if(overrides, [&](const std::string& o) { return o.substr(0, o.find('=')) == key; });
    overrides.push_back(e);
  }
  return paper_scenario(overrides);
}

void expect_agreeing_records(const Recorder& simulated, const Recorder& model) {
  ASSERT_EQ(simulated.policies().size(), model.policies().size());
  for (std::size_t p = 0; p < model.policies().size(); ++p) {
    const PolicyRecord& s = simulated.policies()[p];
    const PolicyRecord& m = model.policies()[p];
    ASSERT_EQ(s.episodes.size(), m.episodes.size());
    EXPECT_EQ(s.orders, m.orders) << m.policy;
    ASSERT_EQ(s.evaluation.legs.size(), m.evaluation.legs.size()) << m.policy;
    for (std::size_t l = 0; l < m.evaluation.legs.size(); ++l) {
      const LegRecord& sl = s.evaluation.legs[l];
      const LegRecord& ml = m.evaluation.legs[l];
      EXPECT_NEAR(sl.service_end_s, ml.service_end_s, 1e-6 * std::max(1.0, ml.service_end_s)) << m.policy << " leg " << l;
      EXPECT_EQ(sl.failure, ml.failure) << m.policy << " leg " << l;
      EXPECT_EQ(sl.upload_los, ml.upload_los) << m.policy << " leg " << l;
      EXPECT_EQ(sl.uploaded_bytes, ml.uploaded_bytes) << m.policy << " leg " << l;
    }
    EXPECT_NEAR(s.evaluation.totals.revenue, m.evaluation.totals.revenue, 1e-6 * std::abs(m.evaluation.totals.revenue));
  }
}

TEST(RandomChannel, SimulationAndModelWorldDrawAndWalkTheSameChannel) {
  const Scenario scenario = random_channel_scenario({});
  Simulation simulation(scenario, {});
  const Recorder simulated = simulation.run();
  const Recorder model = run_in_model(scenario, simulation.problem());
  expect_agreeing_records(simulated, model);
  // The channel is random: hovers differ from the prediction, and both LoS states occur (P_LoS = 0.85 above).
  int los = 0, nlos = 0, off_prediction = 0;
  const DecisionProblem& problem = simulation.problem();
  for (const PolicyRecord& record : simulated.policies()) {
    for (const LegRecord& leg : record.evaluation.legs) {
      los += leg.upload_los == 1;
      nlos += leg.upload_los == 0;
      const double predicted_s = problem.node(leg.node).service.upload_time_s(leg.uploaded_bytes);
      off_prediction += std::abs(leg.service_end_s - leg.arrive_s - predicted_s) > 1e-3 * predicted_s;
    }
  }
  EXPECT_GT(los, 0);
  EXPECT_GT(off_prediction, 10);
  EXPECT_EQ(los + nlos, 2 * problem.node_count());
}

// Routes without latency (the default): SimGrid would keep each faded upload at its first block's rate or
// below, unless the node starts it unbounded (SensorNode's put_unbounded).
TEST(RandomChannel, WithoutLatencyBothWorldsStillAgree) {
  const Scenario scenario = random_channel_scenario({"radio.latency_s=0"});
  Simulation simulation(scenario, {});
  expect_agreeing_records(simulation.run(), run_in_model(scenario, simulation.problem()));
}

TEST(RandomChannel, WithFaultsBothWorldsStillAgree) {
  const Scenario scenario = random_channel_scenario(
      {"uav.hover_timeout_s=20", "faults.silent=2", "faults.node_off=4 30 90", "faults.link_down=6 0 120"});
  Simulation simulation(scenario, {});
  expect_agreeing_records(simulation.run(), run_in_model(scenario, simulation.problem()));
}

TEST(RandomChannel, AnUploadThatOutlastsTheTimeoutIsGivenUp) {
  // 16 Mbit over 200 kHz: with line of sight (53 dB, about 17.6 bit/s/Hz) some 4.5 s, without (21.5 dB,
  // about 7 bit/s/Hz) some 11 s; the expected time (about 5.5 s) fits an 8 s timeout, NLoS uploads do not.
  Scenario scenario =
      random_channel_scenario({"nodes.data_bytes=2000000", "nodes.buffer_bytes=2000000", "uav.hover_timeout_s=8"});
  scenario.policies = {"greedy"};
  Simulation simulation(scenario, {});
  const Recorder simulated = simulation.run();
  expect_agreeing_records(simulated, run_in_model(scenario, simulation.problem()));
  int timeouts = 0, served = 0;
  for (const LegRecord& leg : simulated.policies()[0].evaluation.legs) {
    if (leg.failure == ServiceFailure::timeout) {
      ++timeouts;
      EXPECT_EQ(leg.upload_los, 0);
      EXPECT_NEAR(leg.service_end_s - leg.arrive_s, 8.0, 1e-9);
      EXPECT_EQ(leg.uploaded_bytes, 0.0);
    } else {
      ++served;
      EXPECT_EQ(leg.uploaded_bytes, 2000000.0);
    }
  }
  EXPECT_GT(served, 0);
  EXPECT_GT(timeouts, 0);
  EXPECT_EQ(timeouts + served, simulation.problem().node_count());
}

// Collection in flight in SimGrid: the UAV sets the node's link to each step's rate as it flies; SimGrid's
// flow progress must give the step rule's bytes and hover (the model world's, held to hand values in
// tests/radio_test.cpp), for every policy's legs, whether the upload ends in flight or not: at 200 kHz (some
// 3.5 Mbit/s) the 6 s within 30 m carry 30 kB whole, and 4 MB not.
void expect_in_flight_step_rule(const std::string& data, const std::string& latency = "radio.latency_s=0.01") {
  {
    const Scenario scenario = paper_scenario({"policy=greedy,double-q", "training.episodes=40", "training.epsilon_hold=10",
                                              "training.epsilon_zero=30", data, "nodes.buffer_bytes=4000000",
                                              "radio.model=a2g", "radio.bandwidth_hz=200000", "radio.in_flight_range_m=30",
                                              "radio.rate_step_s=0.25", latency});
    Simulation simulation(scenario, {});
    const Recorder simulated = simulation.run();
    const Recorder model = run_in_model(scenario, simulation.problem());
    expect_same_records_within(simulated, model, 1e-6);
    int ended_in_flight = 0, hovered = 0;
    for (std::size_t p = 0; p < model.policies().size(); ++p) {
      const auto& sl = simulated.policies()[p].evaluation.legs;
      const auto& ml = model.policies()[p].evaluation.legs;
      for (std::size_t l = 0; l < ml.size(); ++l) {
        EXPECT_NEAR(sl[l].in_flight_bytes, ml[l].in_flight_bytes, 1e-6 * std::max(1.0, ml[l].in_flight_bytes));
        EXPECT_NEAR(sl[l].upload_start_s, ml[l].upload_start_s, 1e-6);
        EXPECT_NEAR(sl[l].upload_end_s, ml[l].upload_end_s, 1e-6);
        EXPECT_GT(ml[l].in_flight_bytes, 0.0);
        ended_in_flight += ml[l].upload_end_s < ml[l].arrive_s;
        hovered += ml[l].service_end_s > ml[l].arrive_s;
      }
    }
    EXPECT_GT(ended_in_flight + hovered, 0) << data;
    if (data == "nodes.data_bytes=30000") {
      EXPECT_GT(ended_in_flight, 0);
    } else {
      EXPECT_GT(hovered, 0);
    }
  }
}

TEST(InFlight, SimulationFollowsTheStepRuleWhenTheUavHoversForTheRest) { expect_in_flight_step_rule("nodes.data_bytes=4000000"); }

TEST(InFlight, SimulationFollowsTheStepRuleWhenUploadsEndInFlight) { expect_in_flight_step_rule("nodes.data_bytes=30000"); }

// Routes without latency (the default): SimGrid would hold each flow to its link's bandwidth when it started,
// the first step's, slower than the later steps as the UAV closes in, unless the node starts it unbounded.
TEST(InFlight, SimulationFollowsTheStepRuleWithoutLatency) {
  expect_in_flight_step_rule("nodes.data_bytes=4000000", "radio.latency_s=0");
}

// Common random numbers: each policy's run starts the channel's draws again, so policies run one after
// another meet the same draws upload by upload. Right above a node P_LoS is the same for every node, so the
// k-th upload of every policy's evaluation has the same LoS state, whatever node it is.
TEST(RandomChannel, EachPolicysRunMeetsTheSameDraws) {
  Scenario scenario = random_channel_scenario({});
  scenario.policies = {"greedy", "random", "ils"};
  Simulation simulation(scenario, {});
  const Recorder& recorder = simulation.run();
  std::vector<std::vector<int>> los;
  for (const PolicyRecord& record : recorder.policies()) {
    los.emplace_back();
    for (const LegRecord& leg : record.evaluation.legs) los.back().push_back(leg.upload_los);
  }
  ASSERT_EQ(los.size(), 3u);
  EXPECT_EQ(los[0], los[1]);
  EXPECT_EQ(los[0], los[2]);
  EXPECT_NE(recorder.policies()[0].evaluation.order, recorder.policies()[1].evaluation.order);
}
