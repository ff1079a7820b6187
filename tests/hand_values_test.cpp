// The simulation, and the engine-free model world, against numbers worked out here by hand from the
// paper's formulas for three nodes at chosen coordinates. Nothing below calls uavsim's propulsion, revenue
// or decision-problem code: P(V) (Zeng, Xu and Zhang 2019, eq. 12, with the paper's Table I), the revenue
// (the paper's eq. 5), the upload time and the discounted return are written out again, so that a
// mistake shared by the two engines (which use one cost code) cannot pass unseen, as it would in
// Simulation.ZeroDataEqualsTheAnalyticModel alone.
//
// The layout: start (0, 0); node-1 (0, 60) priority 1; node-2 (80, 60) priority 2; node-3 (80, 0) priority 4.
// Distances: start-1 60 m, start-2 100 m, start-3 80 m, 1-2 80 m, 1-3 100 m, 2-3 60 m (3-4-5 triangles).
// Each node holds 12500 bytes, uploaded at 250 kbit/s with 10 ms of latency: a hover of 0.41 s. Greedy flies
// 1, 2, 3 (200 m); the best discounted return is 3, 2, 1 (220 m: the priority-4 node first), by about 370.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <vector>

#include "uavsim/run/mission.hpp"
#include "uavsim/run/model_world.hpp"
#include "uavsim/scenario/scenario_reader.hpp"
#include "uavsim/sim/simulation.hpp"

using namespace uavsim;

namespace {

const char* const kScenario = R"(name = three-by-hand
policy = greedy,optimal,double-q
seed = 1
[uav]
start_m = 0 0
speed_mps = 5
[nodes]
node = 0 60 1
node = 80 60 2
node = 80 0 4
data_bytes = 12500
[radio]
rate_bps = 250000
latency_s = 0.01
)";

// ---- the paper's formulas, by hand -------------------------------------------------------------------
constexpr double kSpeed = 5.0;  // V, m/s
constexpr double kW1 = 30.0, kW2 = 7.5, kW3 = 0.1, kGamma = 0.95;  // Table I

/// P(V) = P0 (1 + 3V^2/U^2) + Pi (sqrt(1 + V^4/(4 v0^4)) - V^2/(2 v0^2))^(1/2) + 1/2 d0 rho s A V^3, Table I.
double power_w(double v) {
  const double p0 = 29.4, pi = 206.5, u = 96.0, v0 = 7.5, d0 = 0.9, rho = 1.225, s = 0.1, a = 0.181;
  return p0 * (1.0 + 3.0 * v * v / (u * u)) +
         pi * std::sqrt(std::sqrt(1.0 + std::pow(v, 4) / (4.0 * std::pow(v0, 4))) - v * v / (2.0 * v0 * v0)) +
         0.5 * d0 * rho * s * a * v * v * v;
}

const std::array<std::array<double, 2>, 4> kWhere = {{{0, 0}, {0, 60}, {80, 60}, {80, 0}}};  // 0: the start
const std::array<int, 3> kPriority = {1, 2, 4};
const double kHoverS = 12500.0 * 8.0 / 250000.0 + 0.01;  // bytes * 8 / rate + latency

struct Expected {
  std::vector<double> leg_distance_m, leg_energy_j, leg_revenue, arrive_s, service_end_s;
  std::vector<double> delay_s = std::vector<double>(3);
  double revenue = 0, discounted = 0, energy_j = 0, distance_m = 0, duration_s = 0;
};

/// A tour flown in ORDER (0-based nodes), step by step: flight d/V at P(V), hover at P(0), eq. 5 per step.
Expected by_hand(const std::vector<int>& order) {
  Expected e;
  int at = 0;
  double now_s = 0.0, discount = 1.0;
  std::array<int, 3> waiting = kPriority;
  for (int node : order) {
    const double d = std::hypot(kWhere[node + 1][0] - kWhere[at][0], kWhere[node + 1][1] - kWhere[at][1]);
    const double flight_s = d / kSpeed;
    const double t_s = flight_s + kHoverS;
    const double energy_j = power_w(kSpeed) * flight_s + power_w(0.0) * kHoverS;
    int others = 0;
    for (int i = 0; i < 3; ++i) others += i == node ? 0 : waiting[i];
    const double r = kW1 * waiting[node] - kW2 * others * t_s - kW3 * energy_j;  // eq. 5
    e.leg_distance_m.push_back(d);
    e.leg_energy_j.push_back(energy_j);
    e.leg_revenue.push_back(r);
    e.arrive_s.push_back(now_s + flight_s);
    now_s += t_s;
    e.service_end_s.push_back(now_s);
    e.delay_s[node] = now_s;
    e.revenue += r;
    e.discounted += discount * r;
    discount *= kGamma;
    e.energy_j += energy_j;
    e.distance_m += d;
    waiting[node] = 0;
    at = node + 1;
  }
  e.duration_s = now_s;
  return e;
}

/// The order of largest discounted return over all six, by brute force.
std::vector<int> best_order() {
  std::vector<int> order = {0, 1, 2}, best = order;
  do {
    if (by_hand(order).discounted > by_hand(best).discounted) best = order;
  } while (std::next_permutation(order.begin(), order.end()));
  return best;
}

void expect_near(double measured, double hand, const std::string& what) {
  EXPECT_NEAR(measured, hand, 1e-9 * std::max(1.0, std::abs(hand))) << what;
}

void expect_by_hand(const PolicyRecord& record, const std::vector<int>& order) {
  const Expected e = by_hand(order);
  const Evaluation& ev = record.evaluation;
  ASSERT_EQ(ev.order, order) << record.policy;
  ASSERT_EQ(ev.legs.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string leg = record.policy + " leg " + std::to_string(k + 1);
    expect_near(ev.legs[k].distance_m, e.leg_distance_m[k], leg + " distance");
    expect_near(ev.legs[k].arrive_s, e.arrive_s[k], leg + " arrival");
    expect_near(ev.legs[k].service_end_s, e.service_end_s[k], leg + " end of upload");
    expect_near(ev.legs[k].energy_j, e.leg_energy_j[k], leg + " energy");
    expect_near(ev.legs[k].revenue, e.leg_revenue[k], leg + " revenue");
  }
  for (std::size_t i = 0; i < 3; ++i) expect_near(ev.service_delay_s[i], e.delay_s[i], record.policy + " delay");
  expect_near(ev.totals.revenue, e.revenue, record.policy + " revenue");
  expect_near(ev.totals.discounted_return, e.discounted, record.policy + " discounted return");
  expect_near(ev.totals.energy_j, e.energy_j, record.policy + " energy");
  expect_near(ev.totals.distance_m, e.distance_m, record.policy + " distance");
  expect_near(ev.totals.duration_s, e.duration_s, record.policy + " duration");
}

Scenario scenario() {
  std::istringstream in(kScenario);
  return read_scenario(in, "three-by-hand.ini");
}

}  // namespace

TEST(ByHand, TheHandFormulasGiveTheKnownValues) {
  // P(5 m/s) = 215.836 W and P(0) = P0 + Pi = 235.9 W (docs/model.md); greedy's legs are 60, 80 and 60 m.
  EXPECT_NEAR(power_w(5.0), 215.836, 1e-3);
  EXPECT_DOUBLE_EQ(power_w(0.0), 235.9);
  EXPECT_DOUBLE_EQ(kHoverS, 0.41);
  const Expected greedy = by_hand({0, 1, 2});
  EXPECT_EQ(greedy.leg_distance_m, (std::vector<double>{60.0, 80.0, 60.0}));
  // Step 1: 12.41 s while node-2 (2) and node-3 (4) wait: R1 = 30 * 1 - 7.5 * 6 * 12.41 - 0.1 * E1.
  EXPECT_NEAR(greedy.leg_revenue[0], 30.0 - 558.45 - 0.1 * (215.836 * 12.0 + 235.9 * 0.41), 0.01);
  EXPECT_NEAR(greedy.duration_s, 40.0 + 3 * 0.41, 1e-12);
  // Over the six orders, the best discounted return serves the priority-4 node first: 3, 2, 1.
  EXPECT_EQ(best_order(), (std::vector<int>{2, 1, 0}));
  EXPECT_GT(by_hand({2, 1, 0}).discounted - by_hand({0, 1, 2}).discounted, 300.0);
}

TEST(ByHand, TheSimulationMeetsThePapersFormulas) {
  Simulation simulation(scenario(), {});
  const Recorder recorded = simulation.run();
  ASSERT_EQ(recorded.policies().size(), 3u);
  // Greedy: the nearest waiting node each time: node-1 (60 m), node-2 (80 m against 100 m), node-3.
  expect_by_hand(recorded.policies()[0], {0, 1, 2});
  // The exact optimum, and double-q after the paper's 8000 episodes: the best of the six orders (3, 2, 1).
  const std::vector<int> best = best_order();
  expect_by_hand(recorded.policies()[1], best);
  expect_by_hand(recorded.policies()[2], best);
}

TEST(ByHand, TheModelWorldMeetsThePapersFormulas) {
  const Scenario s = scenario();
  Simulation simulation(s, {});  // for its decision problem only: the platform's service times
  Recorder recorded;
  const RunSettings settings = run_settings(s);
  auto runs = make_policy_runs(settings, simulation.problem(), recorded);
  ModelWorld world(simulation.problem(), &s.faults);
  run_policies(settings, simulation.problem(), runs, world);
  expect_by_hand(recorded.policies()[0], {0, 1, 2});
  expect_by_hand(recorded.policies()[1], best_order());
  expect_by_hand(recorded.policies()[2], best_order());
}
