// Whole-simulation tests: SimGrid actors against the analytic model. One engine per process, and ctest
// runs every test in its own process (gtest_discover_tests).

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "uavsim/common/errors.hpp"
#include "uavsim/model/radio.hpp"
#include "uavsim/run/mission.hpp"
#include "uavsim/run/model_world.hpp"
#include "uavsim/scenario/scenario_reader.hpp"
#include "uavsim/sim/simulation.hpp"

#include <simgrid/s4u/Engine.hpp>

using namespace uavsim;

namespace {

Scenario paper_scenario(const std::vector<std::string>& overrides) {
  std::ifstream file(UAVSIM_SOURCE_DIR "/scenarios/paper-scenario1.ini");
  return read_scenario(file, "paper-scenario1.ini", overrides);
}

/// The same scenario run in the engine-free model world.
Recorder run_in_model(const Scenario& scenario, const DecisionProblem& problem) {
  Recorder recorder;
  auto runs = make_policy_runs(scenario, problem, recorder);
  ModelWorld world(problem);
  run_policies(scenario, problem, runs, world);
  return recorder;
}

void expect_close(double simulated, double model, const std::string& what) {
  EXPECT_NEAR(simulated, model, 1e-9 * std::max(1.0, std::abs(model))) << what;
}

void expect_same_records(const Recorder& simulated, const Recorder& model) {
  ASSERT_EQ(simulated.policies().size(), model.policies().size());
  for (std::size_t p = 0; p < model.policies().size(); ++p) {
    const PolicyRecord& s = simulated.policies()[p];
    const PolicyRecord& m = model.policies()[p];
    ASSERT_EQ(s.episodes.size(), m.episodes.size()) << m.policy;
    for (std::size_t e = 0; e < m.episodes.size(); ++e) {
      expect_close(s.episodes[e].totals.revenue, m.episodes[e].totals.revenue, m.policy + " episode revenue");
      expect_close(s.episodes[e].totals.energy_j, m.episodes[e].totals.energy_j, m.policy + " episode energy");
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

TEST(Simulation, ZeroDataEqualsTheAnalyticModel) {
  const Scenario scenario = paper_scenario({"policy=greedy,optimal,double-q,q-learning,random", "training.episodes=1500",
                                            "training.epsilon_hold=200", "training.epsilon_zero=1200"});
  Simulation simulation(scenario, {});
  const Recorder simulated = simulation.run();
  expect_same_records(simulated, run_in_model(scenario, simulation.problem()));
  // The paper's negligible service time: no hover at all.
  for (const LegRecord& leg : simulated.policies()[0].evaluation.legs) EXPECT_EQ(leg.service_end_s, leg.arrive_s);
}

TEST(Simulation, HoverLastsTheUploadExactly) {
  const double bytes = 12345.0;
  const Scenario scenario = paper_scenario({"policy=greedy,double-q", "training.episodes=300", "training.epsilon_hold=100",
                                            "training.epsilon_zero=250", "nodes.data_bytes=12345",
                                            "radio.rate_bps=250000", "radio.latency_s=0.0123"});
  Simulation simulation(scenario, {});
  const double expected_s = bytes * 8.0 / 250000.0 + 0.0123;
  for (int i = 0; i < simulation.problem().node_count(); ++i) {
    EXPECT_DOUBLE_EQ(simulation.problem().node(i).service_time_s, expected_s);
  }
  const Recorder simulated = simulation.run();
  for (const PolicyRecord& record : simulated.policies()) {
    for (const LegRecord& leg : record.evaluation.legs) {
      EXPECT_NEAR(leg.service_end_s - leg.arrive_s, expected_s, 1e-9) << record.policy << " leg " << leg.leg;
    }
  }
  expect_same_records(simulated, run_in_model(scenario, simulation.problem()));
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
    EXPECT_DOUBLE_EQ(simulation.problem().node(i).service_time_s, upload_time_s(1000.0, 250000.0, 0.0));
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
