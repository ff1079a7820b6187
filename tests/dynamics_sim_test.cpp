// The dynamic system in the simulation: node death at the exact instant, priorities from residual
// energy, rounds and the return to base, the UAV's battery swaps, buffers that overflow, and online
// learning against a frozen policy. One SimGrid engine per test process.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numeric>
#include <set>
#include <sstream>

#include "uavsim/model/radio.hpp"
#include "uavsim/scenario/scenario_reader.hpp"
#include "uavsim/sim/simulation.hpp"

using namespace uavsim;

namespace {

Scenario scenario(const std::vector<std::string>& overrides) {
  std::ifstream file(UAVSIM_SOURCE_DIR "/scenarios/paper-scenario1.ini");
  return read_scenario(file, "paper-scenario1.ini", overrides);
}

const RoundRecord& round_of(const Recorder& recorder, std::size_t policy, std::size_t round) {
  return recorder.policies().at(policy).rounds.at(round);
}

}  // namespace

TEST(NodeDeath, AnIdleNodeDiesAtTheExactInstantAndNeverAnswers) {
  // node-5 (the greedy tour's first) holds 3 J at 0.1 W: dead at 30 s, before the UAV (36.1 s away) arrives.
  const Scenario s = scenario({"policy=greedy", "uav.hover_timeout_s=5",
                               "nodes.node=275 125 1", "nodes.node=225 225 2", "nodes.node=125 225 4",
                               "nodes.node=275 25 4", "nodes.node=75 175 1 battery_j=3 idle_power_w=0.1",
                               "nodes.node=25 275 3"});
  Simulation simulation(s, {});
  const Recorder& recorder = simulation.run();
  const LegRecord& leg = recorder.policies()[0].evaluation.legs[0];
  ASSERT_EQ(leg.node, 4);
  EXPECT_EQ(leg.failure, ServiceFailure::node_dead);
  EXPECT_NEAR(leg.service_end_s - leg.arrive_s, 5.0, 1e-9);  // the UAV hovered its whole timeout
  EXPECT_TRUE(std::isnan(recorder.policies()[0].evaluation.service_delay_s[4]));
}

TEST(NodeDeath, ANodeDyingMidUploadFailsAtThatInstantAndLosesItsData) {
  // node-5 uploads 25 kB at 250 kbit/s (0.8 s) drawing 2 W from 1 J: it dies 0.5 s into the upload.
  const Scenario s = scenario({"policy=greedy", "mission.mode=rounds", "mission.rounds=1", "nodes.data_bytes=25000",
                               "nodes.node=275 125 1", "nodes.node=225 225 2", "nodes.node=125 225 4",
                               "nodes.node=275 25 4", "nodes.node=75 175 1 battery_j=1000 initial_j=1 idle_power_w=0 tx_power_w=2",
                               "nodes.node=25 275 3"});
  Simulation simulation(s, {});
  const Recorder& recorder = simulation.run();
  const RoundRecord& round = round_of(recorder, 0, 0);
  const LegRecord& leg = round.legs[0];
  ASSERT_EQ(leg.node, 4);
  EXPECT_EQ(leg.failure, ServiceFailure::node_dead);
  EXPECT_NEAR(leg.service_end_s - leg.arrive_s, 0.5, 1e-9);
  const NodeReading& dead = recorder.policies()[0].nodes_at_end[4];
  EXPECT_FALSE(dead.alive);
  EXPECT_NEAR(dead.died_at_s, leg.service_end_s, 1e-9);
  EXPECT_EQ(dead.lost_bytes, 25000.0);
  EXPECT_EQ(round.nodes_alive, 5);
  EXPECT_EQ(round.lost_bytes, 25000.0);
  EXPECT_EQ(round.collected_bytes, 5 * 25000.0);
}

TEST(Rounds, PrioritiesComeFromTheReportedResidualEnergy) {
  // Initial charges at 90%, 60%, 40%, 10%, 80%, 30% of 1000 J, barely drained: the quartile thresholds give
  // priorities 1, 2, 3, 4, 1, 3 for round 2, whatever the scenario's pre-loaded priorities were.
  const Scenario s = scenario({"policy=greedy", "mission.mode=rounds", "mission.rounds=3", "nodes.battery_j=1000",
                               "nodes.idle_power_w=0.00001", "nodes.node=275 125 4 initial_j=900",
                               "nodes.node=225 225 4 initial_j=600", "nodes.node=125 225 1 initial_j=400",
                               "nodes.node=275 25 1 initial_j=100", "nodes.node=75 175 4 initial_j=800",
                               "nodes.node=25 275 1 initial_j=300"});
  Simulation simulation(s, {});
  const Recorder& recorder = simulation.run();
  EXPECT_EQ(round_of(recorder, 0, 0).planned_priority, (std::vector<int>{4, 4, 1, 1, 4, 1}));  // pre-loaded
  EXPECT_EQ(round_of(recorder, 0, 1).planned_priority, (std::vector<int>{1, 2, 3, 4, 1, 3}));  // learned
  EXPECT_EQ(round_of(recorder, 0, 2).planned_priority, (std::vector<int>{1, 2, 3, 4, 1, 3}));
}

TEST(Rounds, EachRoundStartsAndEndsAtTheBase) {
  const Scenario s = scenario({"policy=greedy", "mission.mode=rounds", "mission.rounds=4", "mission.round_interval_s=100"});
  Simulation simulation(s, {});
  const Recorder& recorder = simulation.run();
  const auto& rounds = recorder.policies()[0].rounds;
  ASSERT_EQ(rounds.size(), 4u);
  const DecisionProblem& p = simulation.problem();
  for (std::size_t r = 0; r < rounds.size(); ++r) {
    EXPECT_EQ(rounds[r].legs.front().from_location, 0) << "round " << r + 1;
    const int last = rounds[r].order.back();
    EXPECT_NEAR(rounds[r].home_distance_m, p.home_leg(last + 1).distance_m, 1e-9);
    EXPECT_NEAR(rounds[r].home_energy_j, p.home_leg(last + 1).energy_j, 1e-6);
    if (r + 1 < rounds.size()) {
      // The next round starts after this one's steps, its flight home and the interval.
      EXPECT_NEAR(rounds[r + 1].start_s, rounds[r].start_s + rounds[r].totals.duration_s + rounds[r].home_s + 100.0, 1e-6);
    }
  }
}

TEST(Rounds, TheUavSwapsItsBatteryBeforeAStepCouldStrandIt) {
  // 60 kJ of battery: a round takes about 43 kJ, and each step keeps the flight home and a 60 s hover.
  const Scenario s = scenario({"policy=greedy", "mission.mode=rounds", "mission.rounds=6", "uav.battery_j=60000"});
  Simulation simulation(s, {});
  const Recorder& recorder = simulation.run();
  const DecisionProblem& p = simulation.problem();
  double since_swap_j = 0.0;
  int swaps = 0;
  for (const RoundRecord& r : recorder.policies()[0].rounds) {
    for (const LegRecord& leg : r.legs) {
      if (leg.battery_swaps == 1) {
        ++swaps;
        // The detour: home from where the UAV was, the swap, then out to the node.
        EXPECT_NEAR(leg.distance_m, p.home_leg(leg.from_location).distance_m + p.distance_m(0, leg.node), 1e-6);
        EXPECT_NEAR(leg.arrive_s - leg.depart_s,
                    (p.home_leg(leg.from_location).distance_m + p.distance_m(0, leg.node)) / 5.0 + 300.0, 1e-6);
        since_swap_j = p.energy_j(p.distance_m(0, leg.node) / 5.0, 0.0);
      } else {
        since_swap_j += leg.energy_j;
      }
      // Never planned into: what is left covers the flight home.
      EXPECT_LE(since_swap_j + p.home_leg(leg.node + 1).energy_j, 60000.0 + 1e-6);
    }
    since_swap_j += r.home_energy_j;
  }
  EXPECT_GE(swaps, 3);
  int recorded = 0;
  for (const RoundRecord& r : recorder.policies()[0].rounds) recorded += r.totals.battery_swaps;
  EXPECT_EQ(recorded, swaps);
}

TEST(Rounds, BuffersFillOverflowAndAreCollected) {
  // 1000 bytes/s into 100 kB buffers; rounds every ~800 s: each node's buffer overflows between visits.
  const Scenario s = scenario({"policy=greedy", "mission.mode=rounds", "mission.rounds=5", "nodes.generation_bps=8000",
                               "nodes.buffer_bytes=100000", "radio.rate_bps=2000000"});
  Simulation simulation(s, {});
  const Recorder& recorder = simulation.run();
  const auto& rounds = recorder.policies()[0].rounds;
  for (std::size_t r = 1; r < rounds.size(); ++r) {
    EXPECT_NEAR(rounds[r].collected_bytes, 6 * 100000.0, 1e-6) << "round " << r + 1;  // every buffer full
    EXPECT_GT(rounds[r].lost_bytes, 0.0);
    // Each upload of a full buffer hovers 100 kB at 2 Mbit/s.
    for (const LegRecord& leg : rounds[r].legs) EXPECT_NEAR(leg.service_end_s - leg.arrive_s, 0.4, 1e-9);
  }
  const NodeReading& n = recorder.policies()[0].nodes_at_end[0];
  EXPECT_NEAR(n.generated_bytes, n.lost_bytes + n.buffered_bytes +
                                     [&] {
                                       double collected = 0.0;
                                       for (const RoundRecord& r : rounds) {
                                         for (const LegRecord& leg : r.legs) {
                                           if (leg.node == 0) collected += leg.uploaded_bytes;
                                         }
                                       }
                                       return collected;
                                     }(),
              1e-3);
}

TEST(Rounds, OnlineLearningBeatsAFrozenPolicyWhenPrioritiesChange) {
  // scenarios/dynamic-priorities.ini: the nodes drain at different rates (100 J batteries), so their
  // priorities climb through the quartiles over the mission, each at its own pace: states the offline
  // training never saw. A frozen double-q meets them with its zero rows; an online one goes on learning,
  // from the rounds and from replanning in the model with the priorities it has just learned (model-free
  // updates from the rounds alone do not catch up within 150 rounds: docs/dynamics.md).
  std::ifstream file(UAVSIM_SOURCE_DIR "/scenarios/dynamic-priorities.ini");
  const Scenario online_s = read_scenario(file, "dynamic-priorities.ini", {"policy=double-q"});
  Simulation online(online_s, {});
  const Recorder& recorder = online.run();
  double online_revenue = 0.0;
  for (const RoundRecord& r : recorder.policies()[0].rounds) online_revenue += r.totals.revenue;
  ASSERT_EQ(recorder.policies()[0].rounds.size(), 150u);
  std::set<std::vector<int>> configurations;
  for (const RoundRecord& r : recorder.policies()[0].rounds) configurations.insert(r.planned_priority);
  EXPECT_GE(configurations.size(), 5u) << "the priorities should change several times";

  // Two engines cannot live in one process: the frozen run is a uavsim process of its own.
  const std::string out = ::testing::TempDir() + "uavsim-frozen";
  const std::string command = std::string(UAVSIM_BINARY) + " " UAVSIM_SOURCE_DIR "/scenarios/dynamic-priorities.ini" +
                              " --policy=double-q --mission.learning=false --quiet --output=" + out;
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream rounds_csv(out + "/rounds.csv");
  std::string line;
  std::getline(rounds_csv, line);  // header: policy,round,start_s,revenue,...
  double frozen_revenue = 0.0;
  int frozen_rounds = 0;
  while (std::getline(rounds_csv, line)) {
    std::stringstream row(line);
    std::string policy, round, start, revenue;
    std::getline(row, policy, ',');
    std::getline(row, round, ',');
    std::getline(row, start, ',');
    std::getline(row, revenue, ',');
    frozen_revenue += std::stod(revenue);
    ++frozen_rounds;
  }
  EXPECT_EQ(frozen_rounds, 150);
  RecordProperty("online_revenue", std::to_string(online_revenue));
  RecordProperty("frozen_revenue", std::to_string(frozen_revenue));
  std::printf("revenue over 150 rounds: online %.1f, frozen %.1f\n", online_revenue, frozen_revenue);
  // Revenues are negative: online learning loses at least 10% less (measured: 30% less).
  EXPECT_GT(online_revenue, frozen_revenue + 0.1 * std::abs(frozen_revenue));
}

// ---- data is conserved under every fault, mid-upload ------------------------------------------------
// Two nodes; node-1 (50 m from the start, greedy's first) holds 125 kB and senses 100 B/s: the UAV arrives
// at 10 s and its upload of 126000 B at 250 kbit/s would end at 14.032 s. Each fault strikes in the middle
// of that upload. Whatever happens, every byte a node held or sensed is delivered, lost, or still held.

namespace {

Scenario two_nodes(std::vector<std::string> overrides, const std::string& node_1 = "50 0 4") {
  std::vector<std::string> all{"policy=greedy", "mission.mode=rounds", "mission.rounds=3", "mission.round_interval_s=100",
                               "nodes.data_bytes=125000", "nodes.generation_bps=800", "nodes.node=" + node_1,
                               "nodes.node=50 100 1"};
  all.insert(all.end(), overrides.begin(), overrides.end());
  return scenario(all);
}

/// Held + sensed = delivered + lost + buffered for every node at the end, and what the nodes delivered is
/// what the UAV recorded as collected from them.
void expect_conserved(const PolicyRecord& record) {
  std::vector<double> collected(record.nodes_at_end.size(), 0.0);
  for (const RoundRecord& round : record.rounds) {
    for (const LegRecord& leg : round.legs) {
      if (leg.failure == ServiceFailure::none) collected[leg.node] += leg.uploaded_bytes;
    }
  }
  for (std::size_t i = 0; i < record.nodes_at_end.size(); ++i) {
    const NodeReading& n = record.nodes_at_end[i];
    EXPECT_EQ(n.in_flight_bytes, 0.0) << "node-" << i + 1;
    EXPECT_NEAR(n.initial_bytes + n.initial_lost_bytes + n.generated_bytes,
                n.delivered_bytes + n.lost_bytes + n.buffered_bytes, 1e-6)
        << "node-" << i + 1 << ": held " << n.initial_bytes << " + sensed " << n.generated_bytes << ", delivered "
        << n.delivered_bytes << ", lost " << n.lost_bytes << ", buffered " << n.buffered_bytes;
    EXPECT_EQ(n.delivered_bytes, collected[i]) << "node-" << i + 1;
    EXPECT_GT(n.generated_bytes, 0.0);
  }
}

const LegRecord& first_visit_to(const PolicyRecord& record, int node) {
  for (const LegRecord& leg : record.rounds.at(0).legs) {
    if (leg.node == node) return leg;
  }
  throw std::logic_error("no visit");
}

}  // namespace

TEST(Conservation, ANodeSwitchedOffMidUploadKeepsItsData) {
  Simulation simulation(two_nodes({"faults.node_off=1 12 30"}), {});
  const PolicyRecord& record = simulation.run().policies()[0];
  const LegRecord& leg = first_visit_to(record, 0);
  EXPECT_NEAR(leg.arrive_s, 10.0, 1e-9);
  EXPECT_EQ(leg.failure, ServiceFailure::node_off);
  EXPECT_NEAR(leg.service_end_s, 12.0, 1e-9);
  expect_conserved(record);
  EXPECT_EQ(record.nodes_at_end[0].lost_bytes, 0.0);  // its buffer (1 MB) never overflowed: nothing lost
  EXPECT_GT(record.nodes_at_end[0].delivered_bytes, 125000.0);  // collected in a later round
}

TEST(Conservation, ALinkCutMidUploadKeepsTheData) {
  Simulation simulation(two_nodes({"faults.link_down=1 12 30"}), {});
  const PolicyRecord& record = simulation.run().policies()[0];
  const LegRecord& leg = first_visit_to(record, 0);
  EXPECT_EQ(leg.failure, ServiceFailure::link_down);
  EXPECT_NEAR(leg.service_end_s, 12.0, 1e-9);
  expect_conserved(record);
  EXPECT_EQ(record.nodes_at_end[0].lost_bytes, 0.0);
}

TEST(Conservation, ABatteryThatDiesMidUploadLosesWhatTheNodeHeld) {
  // 4 J at 2 W while transmitting: node-1 dies 2 s into its upload, at 12 s, holding all it ever had.
  Simulation simulation(two_nodes({}, "50 0 4 battery_j=1000 initial_j=4 idle_power_w=0 tx_power_w=2"), {});
  const PolicyRecord& record = simulation.run().policies()[0];
  const LegRecord& leg = first_visit_to(record, 0);
  EXPECT_EQ(leg.failure, ServiceFailure::node_dead);
  EXPECT_NEAR(leg.service_end_s, 12.0, 1e-9);
  expect_conserved(record);
  const NodeReading& dead = record.nodes_at_end[0];
  EXPECT_EQ(dead.delivered_bytes, 0.0);
  EXPECT_NEAR(dead.lost_bytes, 125000.0 + 100.0 * 12.0, 1e-6);  // held and sensed until it died
}

TEST(Conservation, AUavThatGivesUpMidUploadLeavesTheDataBuffered) {
  // Off until 68 s: the upload starts when node-1 comes back, 58 s into the UAV's 60 s hover, and the UAV
  // gives up at 70 s, 2 s into it.
  Simulation simulation(two_nodes({"faults.node_off=1 0 68"}), {});
  const PolicyRecord& record = simulation.run().policies()[0];
  const LegRecord& leg = first_visit_to(record, 0);
  EXPECT_EQ(leg.failure, ServiceFailure::timeout);
  EXPECT_NEAR(leg.service_end_s, 70.0, 1e-9);
  expect_conserved(record);
  EXPECT_EQ(record.nodes_at_end[0].lost_bytes, 0.0);
}

TEST(Conservation, HoldsWithoutFaultsAndWithOverflow) {
  // A 100 kB buffer: 25 kB of the initial 125 kB are lost at once, and sensing overflows between rounds.
  const Scenario s = scenario({"policy=greedy", "mission.mode=rounds", "mission.rounds=3", "mission.round_interval_s=2000",
                               "nodes.data_bytes=125000", "nodes.generation_bps=800", "nodes.buffer_bytes=100000",
                               "nodes.node=50 0 4", "nodes.node=50 100 1"});
  Simulation simulation(s, {});
  const PolicyRecord& record = simulation.run().policies()[0];
  expect_conserved(record);
  for (const NodeReading& n : record.nodes_at_end) EXPECT_GT(n.lost_bytes, 25000.0);
}
