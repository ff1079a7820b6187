// Unit tests of the model: P(V), the revenue, the decision problem's states and legs, the battery and the
// exploration schedule. No SimGrid.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "uavsim/common/errors.hpp"
#include "uavsim/model/battery.hpp"
#include "uavsim/model/decision_problem.hpp"
#include "uavsim/model/radio.hpp"
#include "uavsim/run/epsilon_schedule.hpp"

using namespace uavsim;

TEST(Propulsion, TableOneValues) {
  const RotaryWingParams table1;
  EXPECT_NEAR(propulsion_power_w(table1, 5.0), 215.836, 1e-3);
  EXPECT_NEAR(propulsion_power_w(table1, 0.0), 235.9, 1e-3);
}

TEST(Propulsion, EveryParameterCounts) {
  const RotaryWingParams base;
  const double p5 = propulsion_power_w(base, 5.0);
  double RotaryWingParams::*members[] = {
      &RotaryWingParams::blade_profile_power_w, &RotaryWingParams::induced_power_w,
      &RotaryWingParams::tip_speed_mps,         &RotaryWingParams::mean_induced_velocity_mps,
      &RotaryWingParams::fuselage_drag_ratio,   &RotaryWingParams::air_density_kgpm3,
      &RotaryWingParams::rotor_solidity,        &RotaryWingParams::rotor_disc_area_m2};
  for (auto member : members) {
    RotaryWingParams changed = base;
    changed.*member *= 1.5;
    EXPECT_NE(propulsion_power_w(changed, 5.0), p5);
  }
}

TEST(Propulsion, HandComputedAtTenMetresPerSecond) {
  // P0 (1 + 3*100/96^2) + Pi sqrt(sqrt(1 + 10^4/(4*7.5^4)) - 100/(2*7.5^2)) + 0.5*0.9*1.225*0.1*0.181*1000
  const double blade = 29.4 * (1.0 + 300.0 / 9216.0);
  const double induced = 206.5 * std::sqrt(std::sqrt(1.0 + 10000.0 / (4.0 * 3164.0625)) - 100.0 / 112.5);
  const double parasite = 0.5 * 0.9 * 1.225 * 0.1 * 0.181 * 1000.0;
  EXPECT_NEAR(propulsion_power_w(RotaryWingParams{}, 10.0), blade + induced + parasite, 1e-12);
}

TEST(Revenue, HandComputed) {
  // 30 * 3 - 7.5 * 5 * 10 - 0.1 * 1000 = 90 - 375 - 100
  EXPECT_DOUBLE_EQ(revenue(RevenueWeights{}, 3, 5, 10.0, 1000.0), -385.0);
  EXPECT_DOUBLE_EQ(revenue(RevenueWeights{30000, 7.5, 0.1}, 4, 0, 2.0, 50.0), 120000.0 - 5.0);
}

namespace {
DecisionProblem three_nodes(double service_time_s = 0.0) {
  DecisionProblem::Config c;
  const NodeService service = NodeService::fixed(service_time_s);
  c.nodes = {{{30.0, 40.0}, 3, service}, {{30.0, 0.0}, 1, service}, {{0.0, 80.0}, 4, service}};
  return DecisionProblem(c);
}
}  // namespace

TEST(DecisionProblem, InitialState) {
  const DecisionProblem p = three_nodes();
  const State s = p.initial_state();
  EXPECT_EQ(s.location, 0);
  EXPECT_EQ(s.waiting_count, 3);
  EXPECT_EQ(s.priority, (std::vector<std::uint8_t>{3, 1, 4}));
  EXPECT_EQ(s.priority_sum, 8);
  EXPECT_EQ(s.time_s, 0.0);
  EXPECT_EQ(s.key, 3u + 1u * 5 + 4u * 25);  // location 0, Omega = (3, 1, 4) in base 5
  EXPECT_EQ(p.state_count(), 4u * 125u);
  EXPECT_FALSE(DecisionProblem::is_terminal(s));
}

TEST(DecisionProblem, TransitionsMatchFreshStates) {
  const DecisionProblem p = three_nodes();
  const State s0 = p.initial_state();
  const State s1 = p.next_state(s0, 2, 7.5);
  EXPECT_EQ(s1.location, 3);
  EXPECT_EQ(s1.priority[2], 0);
  EXPECT_EQ(s1.priority_sum, 4);
  EXPECT_EQ(s1.waiting_count, 2);
  EXPECT_EQ(s1.time_s, 7.5);
  const std::vector<int> omega{3, 1, 0};
  EXPECT_EQ(s1.key, p.initial_state(omega, 3).key);
  const State s2 = p.next_state(p.next_state(s1, 0, 1.0), 1, 1.0);
  EXPECT_TRUE(DecisionProblem::is_terminal(s2));
  EXPECT_EQ(s2.key, p.initial_state(std::vector<int>{0, 0, 0}, 2).key);
  EXPECT_LT(s2.key, p.state_count());
}

TEST(DecisionProblem, LegsAndRevenueByHand) {
  const DecisionProblem p = three_nodes();
  const Leg leg = p.leg(p.initial_state(), 0);  // start (0,0) to (30,40): 50 m
  EXPECT_DOUBLE_EQ(leg.distance_m, 50.0);
  EXPECT_DOUBLE_EQ(leg.flight_s, 10.0);
  EXPECT_DOUBLE_EQ(leg.hover_s, 0.0);
  EXPECT_NEAR(leg.energy_j, 2158.36, 1e-2);
  EXPECT_DOUBLE_EQ(p.distance_m(1, 1), 40.0);  // node-1 (30,40) to node-2 (30,0)

  // Serving node-1 (sp 3) first: the others wait with 1 + 4 = 5 for 10 s.
  const StepOutcome step = p.step(p.initial_state(), 0);
  EXPECT_DOUBLE_EQ(step.revenue, 30.0 * 3 - 7.5 * 5 * 10.0 - 0.1 * leg.energy_j);
}

TEST(DecisionProblem, ServiceTimeHoversAtHoverPower) {
  const double service_s = upload_time_s(10000.0, 250000.0, 0.01);  // 0.32 s + 0.01 s
  EXPECT_DOUBLE_EQ(service_s, 0.33);
  const DecisionProblem p = three_nodes(service_s);
  const Leg leg = p.leg(p.initial_state(), 0);
  EXPECT_DOUBLE_EQ(leg.hover_s, service_s);
  EXPECT_DOUBLE_EQ(leg.energy_j, p.flight_power_w() * 10.0 + p.hover_power_w() * service_s);
  EXPECT_DOUBLE_EQ(p.step(p.initial_state(), 0).revenue, 90.0 - 7.5 * 5 * (10.0 + service_s) - 0.1 * leg.energy_j);
}

TEST(DecisionProblem, RejectsBadConfigurations) {
  DecisionProblem::Config none;
  EXPECT_THROW(DecisionProblem{none}, InputError);
  DecisionProblem::Config bad_priority;
  bad_priority.nodes = {{{0.0, 1.0}, 5, {}}};
  EXPECT_THROW(DecisionProblem{bad_priority}, InputError);
  DecisionProblem::Config bad_speed;
  bad_speed.nodes = {{{0.0, 1.0}, 1, {}}};
  bad_speed.speed_mps = 0.0;
  EXPECT_THROW(DecisionProblem{bad_speed}, InputError);
}

// (n + 1) 5^n < 2^64 = 1.8447e19 holds up to n = 25 (26 x 5^25 = 7.75e18) and fails at 26 (27 x 5^26 =
// 4.02e19): keys stop at 25 nodes, and the largest key of a 25-node problem is the last of its range.
TEST(DecisionProblem, StateKeysStopWhereTheyWouldOverflow) {
  auto line_of = [](int n) {
    DecisionProblem::Config c;
    for (int i = 0; i < n; ++i) c.nodes.push_back({{10.0 * i, 0.0}, 4, {}});
    return DecisionProblem(c);
  };
  const DecisionProblem p25 = line_of(25);
  ASSERT_TRUE(p25.keyed());
  std::uint64_t five_to_25 = 1;
  for (int i = 0; i < 25; ++i) five_to_25 *= 5;
  EXPECT_EQ(p25.state_count(), 26u * five_to_25);
  // The UAV over node 25 with every node waiting at priority 4: location 25, digits 4 in base 5.
  const State last = p25.initial_state(std::vector<int>(25, 4), 25);
  EXPECT_EQ(last.key, p25.state_count() - 1);
  EXPECT_FALSE(line_of(26).keyed());
}

TEST(DecisionProblem, AThousandNodesHaveStatesAndSteps) {
  DecisionProblem::Config c;
  for (int i = 0; i < 1000; ++i) c.nodes.push_back({{25.0 + 50.0 * (i % 40), 25.0 + 50.0 * (i / 40)}, 1 + i % 4, {}});
  const DecisionProblem p(c);
  EXPECT_FALSE(p.keyed());
  State s = p.initial_state();
  EXPECT_EQ(s.waiting_count, 1000);
  EXPECT_EQ(s.priority_sum, 250 * (1 + 2 + 3 + 4));
  // Node 999 stands at (25 + 50 * 39, 25 + 50 * 24) = (1975, 1225).
  EXPECT_DOUBLE_EQ(p.distance_m(0, 999), std::hypot(1975.0, 1225.0));
  const StepOutcome step = p.step(s, 999);
  EXPECT_DOUBLE_EQ(step.revenue, 30.0 * 4 - 7.5 * (2500 - 4) * step.leg.flight_s - 0.1 * step.leg.energy_j);
  s = p.next_state(s, 999);
  EXPECT_EQ(s.location, 1000);
  EXPECT_EQ(s.waiting_count, 999);
  EXPECT_FALSE(DecisionProblem::is_waiting(s, 999));
  EXPECT_DOUBLE_EQ(s.time_s, step.leg.duration_s());
}

// The service model by hand: node-1 holds 10 kB at the start and senses 800 bit/s (100 B/s) into a 12 kB
// buffer, over a 80 kbit/s uplink with 0.5 s latency. Arriving at t = 10 s it holds 10000 + 1000 bytes:
// 0.5 + 88000 / 80000 = 1.6 s of hover; at t = 100 s its buffer is full, 12000 bytes: 0.5 + 1.2 = 1.7 s.
TEST(DecisionProblem, ServiceTimeFollowsWhatTheNodeHoldsOnArrival) {
  DecisionProblem::Config c;
  NodeService service;
  service.latency_s = 0.5;
  service.rate_bps = 80000.0;
  service.initial_bytes = 10000.0;
  service.generation_bps = 800.0;
  service.buffer_bytes = 12000.0;
  c.nodes = {{{30.0, 40.0}, 3, service}, {{530.0, 40.0}, 1, {}}};
  const DecisionProblem p(c);
  EXPECT_FALSE(p.fixed_service());
  const State s = p.initial_state();
  EXPECT_DOUBLE_EQ(p.service_time_s(s, 0, 10.0), 1.6);
  EXPECT_DOUBLE_EQ(p.service_time_s(s, 0, 100.0), 1.7);
  // Straight from the start: 50 m at 5 m/s, arriving at 10 s.
  const Leg leg = p.leg(s, 0);
  EXPECT_DOUBLE_EQ(leg.hover_s, 1.6);
  EXPECT_DOUBLE_EQ(leg.energy_j, p.flight_power_w() * 10.0 + p.hover_power_w() * 1.6);
  // Node-2 first, left at t = 110 s: then 500 m (100 s) back to node-1, arriving at 210 s with a full buffer.
  const State later = p.next_state(s, 1, 110.0);
  EXPECT_DOUBLE_EQ(p.leg(later, 0).hover_s, 1.7);
  // A plan's fixed-service legs keep the service time of the plan's start (t = 0: 10 kB, 1.5 s).
  EXPECT_DOUBLE_EQ(p.leg_at_plan_start(s, 0, 0).hover_s, 1.5);
  // What each node held at a round's start, when given, replaces the scenario's data.
  const State round = p.initial_state(std::vector<int>{3, 1}, 0, std::make_shared<const std::vector<double>>(
                                                                     std::vector<double>{2000.0, 0.0}));
  EXPECT_DOUBLE_EQ(p.service_time_s(round, 0, 10.0), 0.5 + 8.0 * 3000.0 / 80000.0);
}

namespace {
// n nodes on a line of 3-m steps (y 0..16 m), each uploading 10 kB over 80 kbit/s after 0.5 s, sensing at
// `generation_bps` (a buffer of 12 kB), the UAV giving up after `hover_timeout_s`.
DecisionProblem line_of_nodes(int n, double hover_timeout_s, double generation_bps) {
  DecisionProblem::Config c;
  NodeService service;
  service.latency_s = 0.5;
  service.rate_bps = 80000.0;
  service.initial_bytes = 10000.0;
  service.generation_bps = generation_bps;
  service.buffer_bytes = 12000.0;
  for (int i = 0; i < n; ++i) c.nodes.push_back({{3.0 * (i + 1), 4.0 * (i % 5)}, 1 + i % 4, service});
  c.hover_timeout_s = hover_timeout_s;
  return DecisionProblem(c);
}
}  // namespace

// Every leg's flight time, and the energy the UAV must hold before it (the flight there, the longest hover
// it may need, the flight home), by hand from the positions: tabled up to kLegTableNodes nodes and computed
// above; the budget a hover timeout, or the node's service time (of the scenario's data, of what sensing
// nodes hold at the arrival, or of a round's own start data).
TEST(DecisionProblem, LegFlightAndEnergyToServeAndReturnByHand) {
  struct Case {
    int n;
    double hover_timeout_s;
    double generation_bps;
    bool round_data;  // the state's nodes held 2 kB at its start, not the scenario's 10 kB
  };
  const double kInf = std::numeric_limits<double>::infinity();
  for (const Case& c : {Case{6, kInf, 0.0, false}, Case{6, kInf, 0.0, true}, Case{6, 30.0, 0.0, false},
                        Case{6, 30.0, 0.0, true}, Case{6, kInf, 800.0, false}, Case{kLegTableNodes + 6, kInf, 0.0, false},
                        Case{kLegTableNodes + 6, 30.0, 800.0, true}}) {
    SCOPED_TRACE("n " + std::to_string(c.n) + ", timeout " + std::to_string(c.hover_timeout_s) + ", sensing " +
                 std::to_string(c.generation_bps) + ", round data " + std::to_string(c.round_data));
    const DecisionProblem p = line_of_nodes(c.n, c.hover_timeout_s, c.generation_bps);
    const double v_mps = p.speed_mps();
    auto position = [&](int location) {
      return location == 0 ? std::pair{0.0, 0.0} : std::pair{3.0 * location, 4.0 * ((location - 1) % 5)};
    };
    std::vector<int> priorities(c.n, 1);
    const StartData start_bytes =
        c.round_data ? std::make_shared<const std::vector<double>>(c.n, 2000.0) : StartData{};
    for (int from = 0; from <= c.n; from += (c.n > 10 ? 7 : 1)) {
      const double now_s = 20.0;  // into the episode: the sensing nodes have gained 20 s of data
      State state = p.initial_state(priorities, from, start_bytes);
      state.time_s = now_s;
      for (int to = 0; to < c.n; ++to) {
        const auto [x0, y0] = position(from);
        const auto [x1, y1] = position(to + 1);
        const double flight_s = std::hypot(x1 - x0, y1 - y0) / v_mps;
        EXPECT_DOUBLE_EQ(p.flight_s(from, to), flight_s) << "leg " << from << " -> " << to;
        EXPECT_EQ(p.flight_s(from, to), p.distance_m(from, to) / v_mps);  // the same division: the same bits
        const double held_bytes = std::min(12000.0, (c.round_data ? 2000.0 : 10000.0) +
                                                        c.generation_bps / 8.0 * (now_s + flight_s));
        const double budget_s = std::isinf(c.hover_timeout_s) ? 0.5 + 8.0 * std::floor(held_bytes) / 80000.0
                                                              : c.hover_timeout_s;
        const double home_s = std::hypot(x1, y1) / v_mps;
        const double expected_j = p.flight_power_w() * (flight_s + home_s) + p.hover_power_w() * budget_s;
        EXPECT_NEAR(p.energy_to_serve_and_return_j(state, to), expected_j, 1e-9 * expected_j)
            << "leg " << from << " -> " << to;
      }
    }
  }
}

// next_state copies the priority vector into a state that held another one (as the episode loop's two
// states do), at every size around the word copies' bounds.
TEST(DecisionProblem, NextStateCopiesThePrioritiesIntoAReusedState) {
  for (int n = 1; n <= 20; ++n) {
    SCOPED_TRACE("n " + std::to_string(n));
    const DecisionProblem p = line_of_nodes(n, 30.0, 0.0);
    const State s = p.initial_state();
    State next = p.initial_state(std::vector<int>(n, 4), n);  // stale: same size, other values
    for (int node = 0; node < n; ++node) {
      p.next_state(s, node, 1.0, next);
      std::vector<std::uint8_t> expected(n);
      for (int i = 0; i < n; ++i) expected[i] = i == node ? 0 : 1 + i % 4;
      EXPECT_EQ(next.priority, expected);
      EXPECT_EQ(next.key, p.initial_state(std::vector<int>(expected.begin(), expected.end()), node + 1).key);
    }
  }
}

TEST(NodeBattery, IntegratesPiecewiseConstantPowerExactly) {
  NodeBattery battery(NodeEnergyParams{100.0, 0.5, 2.0}, 10.0);
  EXPECT_DOUBLE_EQ(battery.residual_j(30.0), 100.0 - 0.5 * 20.0);
  battery.set_power(40.0, 2.0);  // idle until 40 s, then transmitting
  EXPECT_DOUBLE_EQ(battery.residual_j(44.0), 100.0 - 0.5 * 30.0 - 2.0 * 4.0);
  battery.set_power(44.0, 0.5);
  EXPECT_DOUBLE_EQ(battery.residual_j(1000.0), 0.0);  // empty, never negative
}

TEST(EpsilonSchedule, PaperSchedule) {
  const EpsilonSchedule paper;
  EXPECT_EQ(paper.at(1), 1.0);
  EXPECT_EQ(paper.at(1000), 1.0);
  EXPECT_DOUBLE_EQ(paper.at(1001), 5399.0 / 5400.0);
  EXPECT_DOUBLE_EQ(paper.at(3700), 0.5);
  EXPECT_EQ(paper.at(6400), 0.0);
  EXPECT_EQ(paper.at(8000), 0.0);
  const EpsilonSchedule step{10, 10};
  EXPECT_EQ(step.at(10), 1.0);
  EXPECT_EQ(step.at(11), 0.0);
}
