// The fleet, the a2g channel and the shared medium in the simulation, one SimGrid engine per test process:
// claims and revenue of two UAVs worked out by hand, every node served exactly once by four, partitions
// kept, the fleet's loop at K = 1 against the single UAV's in the model world, hovers at the a2g rate and
// shared hovers against hand computations, two UAVs never collecting one node, and data conserved.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

#include "uavsim/common/rng.hpp"
#include "uavsim/run/mission.hpp"
#include "uavsim/run/model_world.hpp"
#include "uavsim/scenario/scenario_reader.hpp"
#include "uavsim/sim/simulation.hpp"

using namespace uavsim;

namespace {

Scenario from_text(const std::string& text, const std::vector<std::string>& overrides = {}) {
  std::istringstream in(text);
  return read_scenario(in, "fleet-test.ini", overrides);
}

Scenario paper_scenario(const std::vector<std::string>& overrides) {
  std::ifstream file(UAVSIM_SOURCE_DIR "/scenarios/paper-scenario1.ini");
  return read_scenario(file, "paper-scenario1.ini", overrides);
}

/// P(V) of the paper's Table I, written out (Zeng, Xu and Zhang 2019, eq. 12), as tests/hand_values_test.cpp.
double power_w(double v) {
  const double p0 = 29.4, pi = 206.5, u = 96.0, v0 = 7.5, d0 = 0.9, rho = 1.225, s = 0.1, a = 0.181;
  return p0 * (1.0 + 3.0 * v * v / (u * u)) +
         pi * std::sqrt(std::sqrt(1.0 + std::pow(v, 4) / (4.0 * std::pow(v0, 4))) - v * v / (2.0 * v0 * v0)) +
         0.5 * d0 * rho * s * a * v * v * v;
}

/// A random layout of `n` nodes on a square of `side_m`, priorities 1..4, as scenario lines.
std::string random_layout(int n, double side_m, std::uint64_t seed) {
  Rng rng(seed);
  std::string text = "[nodes]\n";
  for (int i = 0; i < n; ++i) {
    const double x = side_m * rng.uniform01(), y = side_m * rng.uniform01();
    text += "node = " + std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(1 + rng.below(4)) + "\n";
  }
  return text;
}

/// How many times each node was served in a policy's evaluation: as a visit's node (its upload completed) or
/// collected in range.
std::vector<int> times_served(const PolicyRecord& record, int n) {
  std::vector<int> served(n, 0);
  for (const LegRecord& leg : record.evaluation.legs) {
    if (leg.failure == ServiceFailure::none) ++served[leg.node];
    for (const RangeCollection& c : leg.range) served[c.node] += c.collected ? 1 : 0;
  }
  return served;
}

void expect_conserved(const PolicyRecord& record) {
  std::map<int, double> collected;
  for (const LegRecord& leg : record.evaluation.legs) {
    if (leg.failure == ServiceFailure::none) collected[leg.node] += leg.uploaded_bytes;
    for (const RangeCollection& c : leg.range) collected[c.node] += c.collected ? c.uploaded_bytes : 0.0;
  }
  ASSERT_FALSE(record.nodes_at_end.empty()) << record.policy;
  for (std::size_t i = 0; i < record.nodes_at_end.size(); ++i) {
    const NodeReading& n = record.nodes_at_end[i];
    EXPECT_EQ(n.in_flight_bytes, 0.0) << "node-" << i + 1;
    EXPECT_NEAR(n.initial_bytes + n.initial_lost_bytes + n.generated_bytes,
                n.delivered_bytes + n.lost_bytes + n.buffered_bytes, 1e-6)
        << record.policy << " node-" << i + 1 << ": held " << n.initial_bytes << " + sensed " << n.generated_bytes
        << ", delivered " << n.delivered_bytes << ", lost " << n.lost_bytes << ", buffered " << n.buffered_bytes;
    EXPECT_EQ(n.delivered_bytes, collected[static_cast<int>(i)]) << record.policy << " node-" << i + 1;
  }
}

}  // namespace

// ---- the fleet -----------------------------------------------------------------------------------------

// Two UAVs from (0, 0), greedy, no data. node-1 (100, 0) p1, node-2 (0, 120) p2, node-3 (200, 0) p3,
// node-4 (0, 200) p4. At t = 0 UAV 1 (the first actor) claims the nearest, node-1 (100 m); UAV 2 sees
// node-2, 3, 4 and claims node-2 (120 m). UAV 1 is over node-1 at 20 s and sees node-3 (100 m) and node-4
// (223.6 m): node-3, there at 40 s. UAV 2 is over node-2 at 24 s and sees only node-4 (80 m): there at 40 s.
// Eq. 5 per step, the waiting term over the pool at departure (every node not yet served) less the node:
//   UAV 1, step 1 at 0 s: pool 1+2+3+4 = 10, others 9:  30 * 1 - 7.5 * 9 * 20 - 0.1 * P(V) * 20
//   UAV 2, step 1 at 0 s: pool 10, others 8:              30 * 2 - 7.5 * 8 * 24 - 0.1 * P(V) * 24
//   UAV 1, step 2 at 20 s: node-1 served, pool 9, others 6: 30 * 3 - 7.5 * 6 * 20 - 0.1 * P(V) * 20
//   UAV 2, step 2 at 24 s: pool 2 + ... = 7 (node-2 served), others 3: 30 * 4 - 7.5 * 3 * 16 - 0.1 * P(V) * 16
TEST(Fleet, TwoUavsClaimAndEarnByHand) {
  const Scenario s = from_text(R"(policy = greedy
[fleet]
uavs = 2
[nodes]
node = 100 0 1
node = 0 120 2
node = 200 0 3
node = 0 200 4
)");
  Simulation simulation(s, {});
  const PolicyRecord& record = simulation.run().policies().at(0);
  const double p = power_w(5.0);
  const double r11 = 30 - 7.5 * 9 * 20 - 0.1 * p * 20, r21 = 60 - 7.5 * 8 * 24 - 0.1 * p * 24;
  const double r12 = 90 - 7.5 * 6 * 20 - 0.1 * p * 20, r22 = 120 - 7.5 * 3 * 16 - 0.1 * p * 16;
  ASSERT_EQ(record.uavs.size(), 2u);
  EXPECT_EQ(record.uavs[0].order, (std::vector<int>{0, 2}));
  EXPECT_EQ(record.uavs[1].order, (std::vector<int>{1, 3}));
  EXPECT_EQ(record.evaluation.order, (std::vector<int>{0, 1, 2, 3}));  // by departure, then UAV
  const std::vector<double> revenue{r11, r21, r12, r22};
  const std::vector<double> arrive{20, 24, 40, 40};
  const std::vector<int> uav{0, 1, 0, 1};
  ASSERT_EQ(record.evaluation.legs.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    const LegRecord& leg = record.evaluation.legs[k];
    EXPECT_EQ(leg.uav, uav[k]) << k;
    EXPECT_NEAR(leg.arrive_s, arrive[k], 1e-9) << k;
    EXPECT_NEAR(leg.revenue, revenue[k], 1e-9) << k;
  }
  EXPECT_NEAR(record.uavs[0].totals.revenue, r11 + r12, 1e-9);
  EXPECT_NEAR(record.uavs[0].totals.discounted_return, r11 + 0.95 * r12, 1e-9);
  EXPECT_NEAR(record.uavs[1].totals.energy_j, p * 40, 1e-9);
  EXPECT_NEAR(record.uavs[1].totals.distance_m, 200, 1e-9);
  EXPECT_NEAR(record.evaluation.totals.revenue, r11 + r12 + r21 + r22, 1e-9);
  EXPECT_NEAR(record.evaluation.totals.energy_j, p * 80, 1e-9);
  EXPECT_NEAR(record.makespan_s, 40, 1e-9);
  EXPECT_NEAR(record.evaluation.totals.duration_s, 40, 1e-9);
  const std::vector<double> delay{20, 24, 40, 40};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(record.evaluation.service_delay_s[i], delay[i], 1e-9) << i;
}

TEST(Fleet, FourUavsServeEveryNodeExactlyOnce) {
  // 100 nodes, 4 UAVs in one pool, uploads that take time, with and without the shared medium. A node claimed
  // twice, or finished twice, is a logic error on the board: the run would throw.
  for (const char* range : {"0", "45"}) {
    const Scenario s = from_text(random_layout(100, 600, 3),
                                 {"policy=greedy,random,ils", "fleet.uavs=4", "nodes.data_bytes=200000",
                                  std::string("radio.range_m=") + range, "radio.model=a2g", "ils.restarts=1",
                                  "ils.iterations=5"});
    Simulation simulation(s, {});
    for (const PolicyRecord& record : simulation.run().policies()) {
      const std::vector<int> served = times_served(record, 100);
      for (int i = 0; i < 100; ++i) EXPECT_EQ(served[i], 1) << record.policy << " range " << range << " node-" << i + 1;
      std::set<int> visited;
      for (const LegRecord& leg : record.evaluation.legs) EXPECT_TRUE(visited.insert(leg.node).second) << leg.node;
      int legs = 0;
      for (const UavRecord& u : record.uavs) legs += static_cast<int>(u.order.size());
      EXPECT_EQ(legs, static_cast<int>(record.evaluation.legs.size()));
      for (const UavRecord& u : record.uavs) EXPECT_GT(u.order.size(), 0u) << record.policy;  // all four work
    }
  }
}

TEST(Fleet, EachUavServesOnlyItsPart) {
  for (const char* split : {"kmeans", "sectors"}) {
    const Scenario s = from_text(random_layout(30, 400, 9), {"policy=greedy", "fleet.uavs=3", "fleet.mode=partition",
                                                              std::string("fleet.partition=") + split,
                                                              "fleet.base=0 0", "fleet.base=400 0", "fleet.base=200 400"});
    Simulation simulation(s, {});
    const PolicyRecord& record = simulation.run().policies().at(0);
    ASSERT_EQ(record.uavs.size(), 3u);
    std::size_t parts = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      const UavRecord& u = record.uavs[k];
      parts += u.part.size();
      EXPECT_EQ(u.order.size(), 10u) << split;
      std::vector<int> order = u.order;
      std::sort(order.begin(), order.end());
      EXPECT_EQ(order, u.part) << split << " uav " << k + 1;
    }
    EXPECT_EQ(parts, 30u);
    EXPECT_EQ(record.uavs[1].base_m, (Position{400, 0}));
  }
}

namespace {

void expect_close(double fleet, double single, const std::string& what) {
  EXPECT_NEAR(fleet, single, 1e-9 * std::max(1.0, std::abs(single))) << what;
}

}  // namespace

// The fleet's loop and actors at K = 1 make the single UAV's decisions and records: its view of the board is
// the single UAV's state, its revenue the single UAV's eq. 5. Held to the model world's single-UAV run (the
// simulation equals it with uploads that take time, Simulation.HoverLastsTheUploadExactly), learners included.
TEST(Fleet, OneUavThroughTheFleetEqualsTheSingleUav) {
  const Scenario scenario = paper_scenario({"policy=greedy,double-q,q-learning,ils", "training.episodes=1500",
                                            "training.epsilon_hold=200", "training.epsilon_zero=1200",
                                            "nodes.data_bytes=12345", "radio.latency_s=0.01"});
  Simulation simulation(scenario, {}, true);
  const Recorder fleet = simulation.run();
  Recorder single;
  const RunSettings settings = run_settings(scenario);
  auto runs = make_policy_runs(settings, simulation.problem(), single);
  ModelWorld world(simulation.problem());
  run_policies(settings, simulation.problem(), runs, world);
  ASSERT_EQ(fleet.policies().size(), single.policies().size());
  for (std::size_t p = 0; p < single.policies().size(); ++p) {
    const PolicyRecord& f = fleet.policies()[p];
    const PolicyRecord& m = single.policies()[p];
    ASSERT_EQ(f.episodes.size(), m.episodes.size()) << m.policy;
    for (std::size_t e = 0; e < m.episodes.size(); ++e) {
      expect_close(f.episodes[e].totals.revenue, m.episodes[e].totals.revenue, m.policy + " episode revenue");
      expect_close(f.episodes[e].totals.energy_j, m.episodes[e].totals.energy_j, m.policy + " episode energy");
    }
    EXPECT_EQ(f.orders, m.orders) << m.policy;
    EXPECT_EQ(f.evaluation.order, m.evaluation.order) << m.policy;
    ASSERT_EQ(f.evaluation.legs.size(), m.evaluation.legs.size());
    for (std::size_t l = 0; l < m.evaluation.legs.size(); ++l) {
      expect_close(f.evaluation.legs[l].service_end_s, m.evaluation.legs[l].service_end_s, m.policy + " service end");
      expect_close(f.evaluation.legs[l].revenue, m.evaluation.legs[l].revenue, m.policy + " leg revenue");
    }
    expect_close(f.evaluation.totals.revenue, m.evaluation.totals.revenue, m.policy + " revenue");
    expect_close(f.evaluation.totals.discounted_return, m.evaluation.totals.discounted_return, m.policy + " return");
    expect_close(f.evaluation.totals.energy_j, m.evaluation.totals.energy_j, m.policy + " energy");
    expect_close(f.makespan_s, m.evaluation.totals.duration_s, m.policy + " makespan");
    for (std::size_t i = 0; i < m.evaluation.service_delay_s.size(); ++i) {
      expect_close(f.evaluation.service_delay_s[i], m.evaluation.service_delay_s[i], m.policy + " delay");
    }
  }
}

TEST(Fleet, LearnersTrainEachFromItsOwnTransitions) {
  // Two double-q UAVs train together: a row per UAV per episode, and both end up serving every node once.
  const Scenario s = paper_scenario({"policy=double-q", "fleet.uavs=2", "training.episodes=600",
                                     "training.epsilon_hold=100", "training.epsilon_zero=500"});
  Simulation simulation(s, {});
  const PolicyRecord& record = simulation.run().policies().at(0);
  ASSERT_EQ(record.episodes.size(), 1200u);
  for (std::size_t e = 0; e < record.episodes.size(); ++e) {
    EXPECT_EQ(record.episodes[e].episode, static_cast<int>(e / 2) + 1);
    EXPECT_EQ(record.episodes[e].uav, static_cast<int>(e % 2));
  }
  // Every episode: the two UAVs' orders together are the six nodes, each once.
  for (std::size_t e = 0; e < record.episodes.size(); e += 2) {
    std::multiset<int> nodes;
    for (std::size_t k = e; k < e + 2; ++k) {
      for (std::uint8_t node : record.order_of(record.episodes[k])) nodes.insert(node);
    }
    EXPECT_EQ(nodes, (std::multiset<int>{0, 1, 2, 3, 4, 5})) << "episode " << e / 2 + 1;
  }
  const std::vector<int> served = times_served(record, 6);
  EXPECT_EQ(served, std::vector<int>(6, 1));
}

// ---- the a2g channel and the shared medium -------------------------------------------------------------

TEST(SharedMedium, AHoverRightAboveANodeLastsItsDataOverTheA2gRate) {
  // urban, 100 m: right below, 18114858.7735 bit/s (tests/fleet_model_test.cpp, Channel.A2gAgainstHandValues).
  const Scenario s = paper_scenario({"policy=greedy", "radio.model=a2g", "radio.environment=urban", "uav.altitude_m=100",
                                     "nodes.data_bytes=1000000", "radio.latency_s=0.01"});
  Simulation simulation(s, {});
  const double hover_s = 8e6 / 18114858.7735 + 0.01;
  EXPECT_NEAR(simulation.problem().node(0).service.rate_bps, 18114858.7735, 1e-3);
  const PolicyRecord& record = simulation.run().policies().at(0);
  ASSERT_EQ(record.evaluation.legs.size(), 6u);
  for (const LegRecord& leg : record.evaluation.legs) EXPECT_NEAR(leg.service_end_s - leg.arrive_s, hover_s, 1e-9);
}

// From (0, 0), greedy: node-1 (100, 0), node-2 (200, 0) 100 m from it, node-3 (100, 150) 150 m from it;
// high-rise at 100 m, range 120 m, 1 MB each. Over node-1 the UAV also collects node-2: SimGrid shares the
// receiver (16080208.1 bit/s) with node-2 held to its link's 7551197.6 bit/s, so node-1 ends at 0.937975 s
// and node-2 at 1.059435 s (worked out in tests/fleet_model_test.cpp, DecisionProblemRadio.SharedHoverByHand);
// then node-3 alone, at the rate below: 8e6 / 16080208.1 = 0.497506 s.
TEST(SharedMedium, SimGridSharesTheReceiverAsComputedByHand) {
  const Scenario s = from_text(R"(policy = greedy
[radio]
model = a2g
environment = high-rise
range_m = 120
[nodes]
data_bytes = 1000000
node = 100 0 2
node = 200 0 2
node = 100 150 2
)");
  Simulation simulation(s, {});
  const PolicyRecord& record = simulation.run().policies().at(0);
  const Evaluation& e = record.evaluation;
  ASSERT_EQ(e.order, (std::vector<int>{0, 2}));
  ASSERT_EQ(e.legs[0].range.size(), 1u);
  const RangeCollection& c = e.legs[0].range[0];
  EXPECT_EQ(c.node, 1);
  EXPECT_TRUE(c.collected);
  EXPECT_EQ(c.uploaded_bytes, 1e6);
  EXPECT_NEAR(e.legs[0].target_end_s - e.legs[0].arrive_s, 0.937975, 1e-6);
  EXPECT_NEAR(c.end_s, 1.059435, 1e-6);
  EXPECT_NEAR(e.legs[0].service_end_s - e.legs[0].arrive_s, 1.059435, 1e-6);
  EXPECT_TRUE(e.legs[1].range.empty());
  EXPECT_NEAR(e.legs[1].service_end_s - e.legs[1].arrive_s, 0.497506, 1e-6);
  // The model's prediction, the same rule: SimGrid's ends within its solver's precision.
  std::vector<RangeCollection> predicted;
  const auto hover = simulation.problem().predicted_shared_hover(simulation.problem().initial_state(), 0, 20.0, &predicted);
  EXPECT_NEAR(c.end_s, predicted.at(0).end_s, 1e-9);
  EXPECT_NEAR(e.legs[0].target_end_s - e.legs[0].arrive_s, hover.target_s, 1e-9);
  // Served: all three, node-2 at the end of its own upload.
  EXPECT_NEAR(e.service_delay_s[1], e.legs[0].arrive_s + 1.059435, 1e-6);
  EXPECT_EQ(times_served(record, 3), (std::vector<int>{1, 1, 1}));
  expect_conserved(record);
}

TEST(SharedMedium, TwoUavsInRangeOfOneNodeDoNotBothCollectIt) {
  // UAV 1 from (0, 0) to node-1 (100, 0), UAV 2 from (400, 0) to node-2 (300, 0): both over their nodes at
  // 20 s, node-3 (200, 0) 100 m from each, within both ranges. One of them collects it, the other cannot.
  const Scenario s = from_text(R"(policy = greedy
[fleet]
uavs = 2
base = 0 0
base = 400 0
[radio]
model = a2g
range_m = 110
[nodes]
data_bytes = 500000
node = 100 0 1
node = 300 0 1
node = 200 0 1
)");
  Simulation simulation(s, {});
  const PolicyRecord& record = simulation.run().policies().at(0);
  EXPECT_EQ(times_served(record, 3), (std::vector<int>{1, 1, 1}));
  EXPECT_EQ(record.uavs[0].collected_in_range + record.uavs[1].collected_in_range, 1);
  EXPECT_EQ(record.evaluation.legs.size(), 2u);  // nobody flies to node-3
  expect_conserved(record);
}

TEST(Conservation, HoldsWithAFleetAndTheSharedMedium) {
  // Sensing nodes (800 bit/s into 100 kB buffers, 120 kB at the start: 20 kB lost at once), three UAVs in
  // one pool collecting in range: what every node held and sensed is what it delivered, lost or holds.
  const Scenario s = from_text(random_layout(40, 500, 21),
                               {"policy=greedy,random", "fleet.uavs=3", "radio.model=a2g", "radio.range_m=60",
                                "nodes.data_bytes=120000", "nodes.buffer_bytes=100000", "nodes.generation_bps=800"});
  Simulation simulation(s, {});
  for (const PolicyRecord& record : simulation.run().policies()) {
    expect_conserved(record);
    EXPECT_EQ(times_served(record, 40), std::vector<int>(40, 1)) << record.policy;
    int in_range = 0;
    for (const UavRecord& u : record.uavs) in_range += u.collected_in_range;
    EXPECT_GT(in_range, 0) << record.policy;
  }
}

// Co-channel interference ([radio] channels) by hand: two UAVs from (0, 0) and (0, 60) fly 100 m to nodes at
// (100, 0) and (100, 60) and upload 1 MB each at the same time. On one channel each upload's SINR is
// S / (N + I), with S through the path loss right below (100 m) and I from the other node, 60 m off (the UAV
// at 100 m: d = sqrt(60^2 + 100^2)); on two channels each has S / N. The path loss is written out here.
double path_loss_db(double horizontal_m) {
  const double a = 9.61, b = 0.16, eta_los = 1.0, eta_nlos = 20.0;  // urban, Al-Hourani et al. Table I
  const double theta = std::atan2(100.0, horizontal_m) * 180.0 / M_PI;
  const double p_los = 1.0 / (1.0 + a * std::exp(-b * (theta - a)));
  const double d = std::hypot(horizontal_m, 100.0);
  return 20.0 * std::log10(4.0 * M_PI * 2e9 * d / 299792458.0) + p_los * eta_los + (1.0 - p_los) * eta_nlos;
}

void expect_two_uploads_at(int channels, double expected_hover_s) {
  const Scenario scenario = from_text(
      "policy = greedy\n[fleet]\nuavs = 2\nbase = 0 0\nbase = 0 60\n[nodes]\nnode = 100 0 2\nnode = 100 60 2\n",
      {"radio.model=a2g", "uav.altitude_m=100", "nodes.data_bytes=1000000", "radio.channels=" + std::to_string(channels)});
  Simulation simulation(scenario, {});
  const Recorder& recorder = simulation.run();
  const auto& legs = recorder.policies()[0].evaluation.legs;
  ASSERT_EQ(legs.size(), 2u);
  for (const LegRecord& leg : legs) {
    EXPECT_NEAR(leg.arrive_s, 20.0, 1e-9);
    EXPECT_NEAR(leg.service_end_s - leg.arrive_s, expected_hover_s, 1e-6 * expected_hover_s) << "uav " << leg.uav + 1;
  }
  EXPECT_NE(legs[0].uav, legs[1].uav);
}

double hover_by_hand_s(bool interfered) {
  const double noise_mw = std::pow(10.0, (-174.0 + 60.0) / 10.0);
  const double signal_mw = std::pow(10.0, (20.0 - path_loss_db(0.0)) / 10.0);
  const double interference_mw = interfered ? std::pow(10.0, (20.0 - path_loss_db(60.0)) / 10.0) : 0.0;
  return 8e6 / (1e6 * std::log2(1.0 + signal_mw / (noise_mw + interference_mw)));
}

TEST(Interference, TwoUavsOnOneChannelUploadAtTheSinrRate) { expect_two_uploads_at(1, hover_by_hand_s(true)); }

TEST(Interference, TwoUavsOnTwoChannelsUploadAtTheSnrRate) {
  EXPECT_GT(hover_by_hand_s(true), 1.2 * hover_by_hand_s(false));  // the interference matters here
  expect_two_uploads_at(2, hover_by_hand_s(false));
}

// The rate rises when the interferer ends: node 2 holds 2 MB, node 1 holds 1 MB. Both upload at the SINR
// rate until node 1's upload ends at t1 = 8e6 / r_sinr; node 2's last 1 MB then goes at the SNR rate. The
// routes have no latency, where SimGrid would keep a flow at its starting rate unless uavsim starts it
// unbounded (SensorNode's put_unbounded): node 2 would take 2 t1.
TEST(Interference, AnUploadSpeedsUpWhenTheInterfererEnds) {
  const Scenario scenario = from_text(
      "policy = greedy\n[fleet]\nuavs = 2\nbase = 0 0\nbase = 0 60\n[nodes]\nnode = 100 0 2\n"
      "node = 100 60 2 data_bytes=2000000\n",
      {"radio.model=a2g", "uav.altitude_m=100", "nodes.data_bytes=1000000", "nodes.buffer_bytes=4000000",
       "radio.channels=1", "radio.latency_s=0"});
  Simulation simulation(scenario, {});
  const auto& legs = simulation.run().policies()[0].evaluation.legs;
  ASSERT_EQ(legs.size(), 2u);
  const double t1_s = hover_by_hand_s(true);
  const double sinr_to_snr = hover_by_hand_s(false) / hover_by_hand_s(true);  // r_sinr / r_snr
  for (const LegRecord& leg : legs) {
    const double expected_s = leg.node == 0 ? t1_s : t1_s + t1_s * sinr_to_snr;
    EXPECT_NEAR(leg.service_end_s - leg.arrive_s, expected_s, 1e-6 * expected_s) << "node " << leg.node + 1;
  }
}

// Data is conserved under each of issue 25's features, with faults where the feature takes them: sensing
// nodes, two UAVs in one pool.
void expect_conserved_with(const std::vector<std::string>& feature, bool with_faults) {
  std::vector<std::string> overrides{"policy=greedy,random", "fleet.uavs=2", "radio.model=a2g", "uav.altitude_m=100",
                                     "nodes.data_bytes=200000", "nodes.buffer_bytes=300000", "nodes.generation_bps=800"};
  overrides.insert(overrides.end(), feature.begin(), feature.end());
  Simulation simulation(from_text(random_layout(30, 400, 5), overrides), {});
  for (const PolicyRecord& record : simulation.run().policies()) {
    expect_conserved(record);
    int failures = 0;
    for (const LegRecord& leg : record.evaluation.legs) failures += leg.failure != ServiceFailure::none;
    if (with_faults) {
      EXPECT_GT(failures, 0) << record.policy << ": the faults should bite";
    }
  }
}

const std::vector<std::string> kFaults{"uav.hover_timeout_s=20", "faults.silent=2", "faults.node_off=4 30 90",
                                       "faults.link_down=6 0 120"};

TEST(Conservation, HoldsUnderTheRandomChannelWithFaults) {
  std::vector<std::string> f{"radio.environment=high-rise", "radio.los=random", "radio.shadowing_db=6",
                             "radio.fading=rayleigh", "radio.coherence_s=0.02"};
  f.insert(f.end(), kFaults.begin(), kFaults.end());
  expect_conserved_with(f, true);
}

TEST(Conservation, HoldsWithInterferenceAndFaults) {
  std::vector<std::string> f{"radio.channels=1"};
  f.insert(f.end(), kFaults.begin(), kFaults.end());
  expect_conserved_with(f, true);
}

TEST(Conservation, HoldsCollectingInFlight) {
  expect_conserved_with({"radio.in_flight_range_m=80", "radio.rate_step_s=0.3"}, false);
}
