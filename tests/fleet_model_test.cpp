// The fleet's and the radio's model, without an engine: the a2g channel against values worked out by hand
// from Al-Hourani et al.'s formula, the shared receiver's water-filling against hand-computed phases, the
// decision problem's a2g service time and shared hover, the partitions against hand layouts and brute
// force, the claim board, and the model world with the shared medium.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <set>
#include <stdexcept>

#include "test_support.hpp"
#include "uavsim/common/errors.hpp"
#include "uavsim/model/channel.hpp"
#include "uavsim/model/partition.hpp"
#include "uavsim/model/shared_medium.hpp"
#include "uavsim/policy/greedy.hpp"
#include "uavsim/run/claim_board.hpp"
#include "uavsim/run/episode.hpp"
#include "uavsim/run/model_world.hpp"

using namespace uavsim;

namespace {

A2gParams params(A2gEnvironment environment) {
  A2gParams p;
  p.environment = environment;
  return p;  // f = 2 GHz, B = 1 MHz, P_tx = 20 dBm, N0 = -174 dBm/Hz
}

}  // namespace

// ---- the a2g channel -----------------------------------------------------------------------------------
//
// By hand, with f = 2e9 Hz, c = 299792458 m/s, B = 1e6 Hz (noise -174 + 60 = -114 dBm), P_tx = 20 dBm:
//
// urban (a 9.61, b 0.16, eta 1.0 / 20), h = 100 m, right below (r = 0): theta = 90 degrees,
//   P_LoS = 1 / (1 + 9.61 exp(-0.16 (90 - 9.61))) = 1 / (1 + 9.61 exp(-12.8624)) = 0.999975074538,
//   FSPL = 20 log10(4 pi 2e9 100 / c) = 20 log10(8383.2) = 78.4683831352 dB,
//   PL = 78.4683831352 + 0.999975 * 1.0 + 0.0000249 * 20 = 79.4688567189 dB,
//   SNR = 20 - 79.4688567189 + 114 = 54.5311432811 dB, rate = 1e6 log2(1 + 10^5.45311) = 18114858.77 bit/s.
// urban, r = 100, h = 100: theta = 45, P_LoS = 1 / (1 + 9.61 exp(-0.16 * 35.39)) = 0.967691899947, d = 141.42 m,
//   FSPL = 81.4786830918, PL = 81.4786830918 + 0.96769 + 0.03231 * 20 = 83.0925369928, SNR = 50.9074630072,
//   rate = 16911104.87 bit/s.
// suburban (4.88, 0.43, 0.1 / 21), r = 200, h = 50: theta = atan(0.25) = 14.0362434679 degrees,
//   P_LoS = 1 / (1 + 4.88 exp(-0.43 * 9.156)) = 0.913096199136, d = 206.155 m, FSPL = 84.7522724357,
//   PL = 86.6685618737, SNR = 47.3314381263, rate = 15723190.08 bit/s.
// high-rise (27.23, 0.08, 2.3 / 34), r = 300, h = 100: theta = 18.4349488229, P_LoS = 1 / (1 + 27.23
//   exp(-0.08 * (-8.795))) = 0.0178467944442, d = 316.228 m, FSPL = 88.4683831352, PL = 121.902639751,
//   SNR = 12.0973602487, rate = 4105028.17 bit/s.
// dense urban (12.08, 0.11, 1.6 / 23), right below at h = 300: P_LoS = 0.997716247081, FSPL = 88.0108082296,
//   PL = 89.659680542, SNR = 44.340319458, rate = 14729588.40 bit/s.
struct HandCase {
  A2gEnvironment environment;
  double horizontal_m, altitude_m;
  double theta_deg, los, fspl_db, path_loss_db, snr_db, rate_bps;
};
const HandCase kHandCases[] = {
    {A2gEnvironment::urban, 0, 100, 90, 0.999975074538, 78.4683831352, 79.4688567189, 54.5311432811, 18114858.7735},
    {A2gEnvironment::urban, 100, 100, 45, 0.967691899947, 81.4786830918, 83.0925369928, 50.9074630072, 16911104.8668},
    {A2gEnvironment::suburban, 200, 50, 14.0362434679, 0.913096199136, 84.7522724357, 86.6685618737, 47.3314381263,
     15723190.0785},
    {A2gEnvironment::high_rise, 300, 100, 18.4349488229, 0.0178467944442, 88.4683831352, 121.902639751, 12.0973602487,
     4105028.16556},
    {A2gEnvironment::dense_urban, 0, 300, 90, 0.997716247081, 88.0108082296, 89.659680542, 44.340319458, 14729588.3993},
};

TEST(Channel, A2gAgainstHandValues) {
  for (const HandCase& c : kHandCases) {
    const A2gParams p = params(c.environment);
    const std::string where = std::string(a2g_environment_name(c.environment)) + " r=" + std::to_string(c.horizontal_m) +
                              " h=" + std::to_string(c.altitude_m);
    EXPECT_NEAR(elevation_deg(c.horizontal_m, c.altitude_m), c.theta_deg, 1e-9) << where;
    EXPECT_NEAR(los_probability(a2g_environment_params(c.environment), c.theta_deg), c.los, 1e-11) << where;
    EXPECT_NEAR(free_space_loss_db(p.frequency_hz, std::hypot(c.horizontal_m, c.altitude_m)), c.fspl_db, 1e-9) << where;
    EXPECT_NEAR(a2g_path_loss_db(p, c.horizontal_m, c.altitude_m), c.path_loss_db, 1e-9) << where;
    EXPECT_NEAR(a2g_snr_db(p, c.horizontal_m, c.altitude_m), c.snr_db, 1e-9) << where;
    EXPECT_NEAR(a2g_rate_bps(p, c.horizontal_m, c.altitude_m), c.rate_bps, 1e-3) << where;
  }
}

// The issue's formula, written out here from its text and not from channel.hpp, over every environment, a
// grid of distances and altitudes, and other frequencies, bandwidths, powers and noise densities: the
// channel must give the same rate (to 1e-9 relative) everywhere.
TEST(Channel, A2gEqualsTheIssueFormulaWrittenOutInTheTest) {
  struct Env {
    A2gEnvironment e;
    double a, b, eta_los, eta_nlos;
  };
  const Env envs[] = {{A2gEnvironment::suburban, 4.88, 0.43, 0.1, 21},
                      {A2gEnvironment::urban, 9.61, 0.16, 1.0, 20},
                      {A2gEnvironment::dense_urban, 12.08, 0.11, 1.6, 23},
                      {A2gEnvironment::high_rise, 27.23, 0.08, 2.3, 34}};
  struct Link {
    double f, bw, tx, n0;
  };
  const Link links[] = {{2e9, 1e6, 20, -174}, {5.8e9, 2e7, 10, -170}, {9e8, 2e5, 27, -174}};
  const double pi = 3.14159265358979323846, c = 299792458.0;
  for (const Env& env : envs) {
    for (const Link& l : links) {
      A2gParams p;
      p.environment = env.e;
      p.frequency_hz = l.f;
      p.bandwidth_hz = l.bw;
      p.tx_power_dbm = l.tx;
      p.noise_dbm_per_hz = l.n0;
      for (double h : {10.0, 50.0, 100.0, 300.0, 1000.0}) {
        for (double r : {0.0, 1.0, 30.0, 100.0, 500.0, 2000.0}) {
          const double theta = 180.0 / pi * std::atan(r == 0.0 ? INFINITY : h / r);
          const double p_los = 1.0 / (1.0 + env.a * std::exp(-env.b * (theta - env.a)));
          const double d = std::sqrt(r * r + h * h);
          const double pl = 20.0 * std::log10(4.0 * pi * l.f * d / c) + p_los * env.eta_los + (1.0 - p_los) * env.eta_nlos;
          const double snr = l.tx - pl - (l.n0 + 10.0 * std::log10(l.bw));
          const double rate = l.bw * std::log2(1.0 + std::pow(10.0, snr / 10.0));
          EXPECT_NEAR(a2g_rate_bps(p, r, h), rate, 1e-9 * rate)
              << a2g_environment_name(env.e) << " f=" << l.f << " B=" << l.bw << " h=" << h << " r=" << r;
          Channel channel;
          channel.model = RadioModel::a2g;
          channel.a2g = p;
          channel.altitude_m = h;
          EXPECT_NEAR(channel.rate_bps(r), rate, 1e-9 * rate);
        }
      }
    }
  }
}

TEST(Channel, TheSigmoidTakesDegreesAndTheExcessLossesAreInDecibels) {
  // The two slips the literature's code makes: radians in the sigmoid (at 45 degrees = 0.785 rad, urban
  // P_LoS would be 1 / (1 + 9.61 exp(0.16 * 8.82)) = 0.0245 instead of 0.968), and eta converted with /20.
  const A2gEnvironmentParams urban = a2g_environment_params(A2gEnvironment::urban);
  EXPECT_GT(los_probability(urban, 45.0), 0.96);
  // At 45 degrees the NLoS share adds (1 - P_LoS) * 20 dB: 0.646 dB on top of the LoS term's 0.968 dB.
  const A2gParams p = params(A2gEnvironment::urban);
  EXPECT_NEAR(a2g_path_loss_db(p, 100, 100) - free_space_loss_db(p.frequency_hz, std::hypot(100.0, 100.0)),
              0.967691899947 * 1.0 + (1 - 0.967691899947) * 20.0, 1e-9);
}

TEST(Channel, RateFallsWithDistanceAndTheFixedModelIsFlat) {
  Channel a2g;
  a2g.model = RadioModel::a2g;
  a2g.altitude_m = 100;
  double previous = a2g.rate_below_bps();
  for (double r = 50; r <= 1000; r += 50) {
    EXPECT_LT(a2g.rate_bps(r), previous) << r;
    previous = a2g.rate_bps(r);
  }
  Channel fixed;
  fixed.fixed_rate_bps = 123.0;
  EXPECT_EQ(fixed.rate_bps(0.0), 123.0);
  EXPECT_EQ(fixed.rate_bps(500.0), 123.0);
}

// ---- the shared receiver -------------------------------------------------------------------------------

TEST(SharedMedium, WaterFillingByHand) {
  // C = 10 bit/s; flows A (cap 10, 40 bits), B (cap 2, 8 bits), C (cap 6, 20 bits).
  // Phase 1: equal share 10/3 > B's cap 2, so B gets 2 and A, C share 8: 4 each. B ends at 8/2 = 4 s.
  // Phase 2: A has 40 - 16 = 24 bits left, C 20 - 16 = 4; they share 10: 5 each; C ends 4/5 = 0.8 s later.
  // Phase 3: A alone, 24 - 4 = 20 bits at min(10, 10): 2 s. With a latency of 0.5 s: 7.3, 4.5, 5.3.
  const std::vector<double> bytes{5.0, 1.0, 2.5};
  const std::vector<double> rates{10.0, 2.0, 6.0};
  std::vector<double> end(3);
  shared_upload_ends(bytes, rates, 10.0, 0.5, end);
  EXPECT_NEAR(end[0], 7.3, 1e-12);
  EXPECT_NEAR(end[1], 4.5, 1e-12);
  EXPECT_NEAR(end[2], 5.3, 1e-12);
}

TEST(SharedMedium, ALoneFlowTakesItsOwnRateAndNoDataTakesTheLatency) {
  std::vector<double> end(1);
  shared_upload_ends(std::vector<double>{1000.0}, std::vector<double>{4000.0}, 8000.0, 0.25, end);
  EXPECT_DOUBLE_EQ(end[0], 0.25 + 8000.0 / 4000.0);
  std::vector<double> two(2);
  shared_upload_ends(std::vector<double>{0.0, 1000.0}, std::vector<double>{100.0, 8000.0}, 8000.0, 0.25, two);
  EXPECT_DOUBLE_EQ(two[0], 0.25);
  EXPECT_DOUBLE_EQ(two[1], 0.25 + 1.0);
}

TEST(SharedMedium, TheReceiverIsNeverOverSubscribed) {
  // Random flows: whatever the sharing, the receiver carries at most C, so the last end is at least the
  // total bits over C, and each flow takes at least its bits over its own rate.
  Rng rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int m = 1 + static_cast<int>(rng.below(6));
    std::vector<double> bytes(m), rates(m), end(m);
    double bits = 0.0;
    for (int i = 0; i < m; ++i) {
      bytes[i] = 1.0 + rng.below(100000);
      rates[i] = 1e5 + rng.below(2000000);
      bits += 8 * bytes[i];
    }
    const double capacity = 1e6;
    shared_upload_ends(bytes, rates, capacity, 0.0, end);
    EXPECT_GE(*std::max_element(end.begin(), end.end()) * (1 + 1e-12), bits / capacity);
    for (int i = 0; i < m; ++i) EXPECT_GE(end[i] * (1 + 1e-12), 8 * bytes[i] / rates[i]);
  }
}

// ---- the decision problem with the channel and the shared medium --------------------------------------

namespace {

/// High-rise at 100 m: right below 16.08 Mbit/s, at 100 m 7.55 Mbit/s (below half the receiver's).
DecisionProblem::Config high_rise_line(double range_m, double data_bytes) {
  DecisionProblem::Config config;
  config.channel.model = RadioModel::a2g;
  config.channel.a2g.environment = A2gEnvironment::high_rise;
  config.channel.altitude_m = 100.0;
  config.range_m = range_m;
  const double below_bps = config.channel.rate_below_bps();
  for (double x : {100.0, 200.0, 100.0}) {
    NodeSite site;
    site.position_m = {x, x == 100.0 && !config.nodes.empty() ? 150.0 : 0.0};
    site.priority = 2;
    site.service.rate_bps = below_bps;
    site.service.initial_bytes = data_bytes;
    config.nodes.push_back(site);
  }
  return config;  // node-1 (100, 0), node-2 (200, 0), node-3 (100, 150)
}

}  // namespace

TEST(DecisionProblemRadio, SharedHoverByHand) {
  // Over node-1 with range 120 m: node-2 is 100 m away (in range), node-3 150 m (out). Rates by the
  // formula (high-rise: a 27.23, b 0.08, eta 2.3 / 34; h = 100 m): right below, theta 90, P_LoS = 1 / (1 +
  // 27.23 exp(-0.08 * 62.77)) = 0.84778, PL = 78.4684 + 0.84778 * 2.3 + 0.15222 * 34 = 85.5938 dB, SNR =
  // 48.4062 dB, C = 1e6 log2(1 + 10^4.84062) = 16080208.1 bit/s; at 100 m, theta 45, P_LoS = 1 / (1 + 27.23
  // exp(-0.08 * 17.77)) = 0.13208, PL = 81.4787 + 0.13208 * 2.3 + 0.86792 * 34 = 111.2918 dB, SNR = 22.7082
  // dB, 7551197.6 bit/s.
  // 1 MB each: node-2 is capped at 7.551 Mbit/s (< C / 2), node-1 takes C - 7.551 = 8.529 Mbit/s. node-1's
  // 8e6 bits end at 8e6 / 8529010.5 = 0.937975 s; node-2 has 8e6 - 0.937975 * 7551197.6 = 917170 bits left,
  // alone at its 7.551 Mbit/s: 0.121460 s more, ends at 1.059435 s.
  const DecisionProblem problem(high_rise_line(120.0, 1e6));
  const double c = problem.receiver_rate_bps();
  ASSERT_EQ(problem.in_range(0).size(), 1u);
  const double r2 = problem.in_range(0)[0].rate_bps;
  EXPECT_NEAR(c, 16080208.1, 0.1);
  EXPECT_NEAR(r2, 7551197.6, 0.1);
  const double t1 = 8e6 / (c - r2);
  const double t2 = t1 + (8e6 - t1 * r2) / r2;
  EXPECT_NEAR(t1, 0.937975, 1e-6);
  EXPECT_NEAR(t2, 1.059435, 1e-6);

  const State s = problem.initial_state();
  std::vector<RangeCollection> collected;
  const DecisionProblem::SharedHover hover = problem.predicted_shared_hover(s, 0, 20.0, &collected);
  ASSERT_EQ(collected.size(), 1u);
  EXPECT_EQ(collected[0].node, 1);
  EXPECT_NEAR(hover.target_s, t1, 1e-9);
  EXPECT_NEAR(hover.hover_s, t2, 1e-9);
  EXPECT_NEAR(collected[0].end_s, t2, 1e-9);
  EXPECT_EQ(hover.collected_priority, 2);

  // The step serves both: w1 * 4, the delay term on node-3 alone (sp 2), over the flight and the hover.
  const StepOutcome step = problem.step(s, 0);
  const double t_s = 100.0 / 5.0 + t2;
  EXPECT_NEAR(step.leg.hover_s, t2, 1e-9);
  EXPECT_NEAR(step.revenue, 30.0 * 4 - 7.5 * 2 * t_s - 0.1 * step.leg.energy_j, 1e-9);
}

TEST(DecisionProblemRadio, ANodeInRangeIsTakenOnlyIfEveryUploadStillFitsTheHoverTimeout) {
  DecisionProblem::Config config = high_rise_line(120.0, 1e6);
  config.hover_timeout_s = 1.0;  // node-1 alone takes 0.4975 s, both 1.0594 s: node-2 is left waiting
  const DecisionProblem problem(config);
  std::vector<RangeCollection> collected;
  const DecisionProblem::SharedHover hover = problem.predicted_shared_hover(problem.initial_state(), 0, 20.0, &collected);
  EXPECT_TRUE(collected.empty());
  EXPECT_NEAR(hover.hover_s, 8e6 / problem.receiver_rate_bps(), 1e-12);
}

TEST(DecisionProblemRadio, WithoutRangeTheA2gServiceTimeIsDataOverTheRateBelow) {
  // urban at 100 m: 18114858.7735 bit/s right below (Channel.A2gAgainstHandValues).
  DecisionProblem::Config config = high_rise_line(0.0, 250000.0);
  config.channel.a2g.environment = A2gEnvironment::urban;
  for (NodeSite& site : config.nodes) {
    site.service.rate_bps = config.channel.rate_below_bps();
    site.service.latency_s = 0.01;
  }
  const DecisionProblem problem(config);
  EXPECT_FALSE(problem.shares_medium());
  EXPECT_NEAR(problem.service_time_s(problem.initial_state(), 0, 0.0), 250000.0 * 8 / 18114858.7735 + 0.01, 1e-12);
}

// ---- a fleet's problems share the tables of the nodes ----------------------------------------------------

TEST(DecisionProblemFleet, AnotherUavsProblemHasItsOwnStartAndSharesTheNodes) {
  // The nodes (100, 0), (200, 0), (100, 150); the second UAV's base (100, 75): 75, 125 (sqrt(100^2 + 75^2))
  // and 75 m to them, and the same back; between the nodes, the first problem's (100, 150, sqrt(100^2 +
  // 150^2) = 180.2776 m).
  const DecisionProblem first(high_rise_line(120.0, 1e6));
  const DecisionProblem second(first, Position{100.0, 75.0});
  EXPECT_EQ(second.position_of(0), (Position{100.0, 75.0}));
  EXPECT_EQ(first.position_of(0), (Position{0.0, 0.0}));
  EXPECT_DOUBLE_EQ(second.distance_m(0, 0), 75.0);
  EXPECT_DOUBLE_EQ(second.distance_m(0, 1), 125.0);
  EXPECT_DOUBLE_EQ(second.distance_m(0, 2), 75.0);
  EXPECT_DOUBLE_EQ(first.distance_m(0, 1), 200.0);
  EXPECT_DOUBLE_EQ(second.distance_m(1, 1), 100.0);
  EXPECT_DOUBLE_EQ(second.distance_m(1, 2), 150.0);
  EXPECT_NEAR(second.distance_m(2, 2), std::hypot(100.0, 150.0), 1e-12);
  EXPECT_DOUBLE_EQ(second.home_leg(2).distance_m, 125.0);
  EXPECT_DOUBLE_EQ(second.home_leg(0).distance_m, 0.0);
  EXPECT_DOUBLE_EQ(first.home_leg(2).distance_m, 200.0);
  // Held once: the neighbours over the shared medium are the first problem's own (one list, not a copy).
  ASSERT_EQ(second.in_range(0).size(), 1u);
  EXPECT_EQ(second.in_range(0).data(), first.in_range(0).data());
  // Everything else as a problem built from the same configuration with that start.
  DecisionProblem::Config config = high_rise_line(120.0, 1e6);
  config.start_m = {100.0, 75.0};
  const DecisionProblem alone(config);
  const State s = alone.initial_state();
  for (int from = 0; from <= 3; ++from) {
    for (int node = 0; node < 3; ++node) EXPECT_EQ(second.distance_m(from, node), alone.distance_m(from, node));
  }
  for (int node = 0; node < 3; ++node) {
    EXPECT_EQ(second.step(s, node).revenue, alone.step(s, node).revenue);
    EXPECT_EQ(second.energy_to_serve_and_return_j(s, node), alone.energy_to_serve_and_return_j(s, node));
  }
  EXPECT_EQ(second.initial_state().key, s.key);
}

TEST(DecisionProblemFleet, AnotherUavsBaseIsCheckedAsAStartIs) {
  const DecisionProblem first(high_rise_line(120.0, 1e6));
  EXPECT_THROW(DecisionProblem(first, Position{1e6, 0.0}), SettingError);  // no battery reaches the nodes
  EXPECT_THROW(DecisionProblem(first, Position{std::numeric_limits<double>::infinity(), 0.0}), SettingError);
}

// ---- the model world with the shared medium ------------------------------------------------------------

TEST(DecisionProblemRadio, TheModelWorldServesNodesInRangeOnce) {
  // Greedy from (0, 0): node-1 first, which collects node-2; then node-3, the only one left.
  const DecisionProblem problem(high_rise_line(120.0, 1e6));
  GreedyPolicy greedy(problem);
  ModelWorld world(problem);
  const EpisodeRunner runner(problem, 0.95);
  EpisodeResult result;
  runner.run(greedy, world, EpisodeContext{0, 0.0, false}, true, result);
  EXPECT_EQ(result.order, (std::vector<int>{0, 2}));
  ASSERT_EQ(result.legs.size(), 2u);
  ASSERT_EQ(result.legs[0].range.size(), 1u);
  EXPECT_EQ(result.legs[0].range[0].node, 1);
  EXPECT_TRUE(result.legs[1].range.empty());  // node-2, already served, is not collected again
  // Step 1: 4 priority levels served, node-3's 2 waiting; step 2: node-3's 2, nothing waiting.
  const double t1 = result.legs[0].service_end_s - result.legs[0].depart_s;
  EXPECT_NEAR(result.legs[0].revenue, 120 - 15 * t1 - 0.1 * result.legs[0].energy_j, 1e-9);
  EXPECT_NEAR(result.legs[1].revenue, 60 - 0.1 * result.legs[1].energy_j, 1e-9);
}

// ---- partitions ----------------------------------------------------------------------------------------

TEST(Partition, SectorsByHand) {
  // Eight nodes at the compass points around the base (the first at 10 degrees past east, so that the
  // widest gap is the one from the last, 325, to the first, 10 + 360), K = 4: runs of two by angle,
  // counter-clockwise from the first.
  std::vector<Position> nodes;
  for (double deg : {10.0, 55.0, 100.0, 145.0, 190.0, 235.0, 280.0, 325.0}) {
    nodes.push_back({100 * std::cos(deg * M_PI / 180), 100 * std::sin(deg * M_PI / 180)});
  }
  // Shuffle the file order so that the answer does not follow the index.
  std::vector<int> perm{3, 0, 6, 1, 7, 4, 2, 5};
  std::vector<Position> shuffled;
  for (int i : perm) shuffled.push_back(nodes[i]);
  const std::vector<Position> bases(4, Position{0, 0});
  const std::vector<int> uav = partition_sectors(shuffled, bases);
  std::vector<int> by_angle(8);
  for (int i = 0; i < 8; ++i) by_angle[perm[i]] = uav[i];
  // One base: parts go to UAVs in the order they were cut (greedy matching, ties to the lowest).
  EXPECT_EQ(by_angle[0], by_angle[1]);
  EXPECT_EQ(by_angle[2], by_angle[3]);
  EXPECT_EQ(by_angle[4], by_angle[5]);
  EXPECT_EQ(by_angle[6], by_angle[7]);
  EXPECT_EQ(std::set<int>(by_angle.begin(), by_angle.end()).size(), 4u);
}

TEST(Partition, EachPartGoesToTheNearestBase) {
  // Two clusters far apart, two bases each next to one: each UAV gets the cluster at its base.
  std::vector<Position> nodes{{0, 0}, {10, 0}, {0, 10}, {1000, 1000}, {1010, 1000}, {1000, 1010}};
  for (auto split : {&partition_kmeans, &partition_sectors}) {
    const std::vector<int> uav = (*split)(nodes, {{1000, 990}, {-10, 0}});
    EXPECT_EQ(uav, (std::vector<int>{1, 1, 1, 0, 0, 0}));
  }
}

namespace {

/// The least spread over every balanced split of `nodes` into two, by brute force.
double best_balanced_spread(const std::vector<Position>& nodes) {
  const int n = static_cast<int>(nodes.size());
  double best = INFINITY;
  for (unsigned mask = 0; mask < (1u << n); ++mask) {
    const int ones = __builtin_popcount(mask);
    if (ones != n / 2 && ones != (n + 1) / 2) continue;
    std::vector<int> part(n);
    for (int i = 0; i < n; ++i) part[i] = (mask >> i) & 1u;
    best = std::min(best, partition_spread_m2(nodes, part, 2));
  }
  return best;
}

}  // namespace

TEST(Partition, BalancedKMeansAgainstBruteForce) {
  // 30 random layouts of 9 nodes on the paper's grid, 2 UAVs: every split balanced (4 and 5), and the
  // heuristic's spread (sum of squared distances to the parts' centroids) against the best balanced split.
  // Measured: the best on 29 of 30, the other 7.4% above it.
  Rng rng(11);
  int optimal = 0;
  double worst_ratio = 1.0;
  for (int trial = 0; trial < 30; ++trial) {
    const DecisionProblem::Config config = test::random_grid_problem(rng, 9);
    std::vector<Position> nodes;
    for (const NodeSite& site : config.nodes) nodes.push_back(site.position_m);
    const std::vector<int> uav = partition_kmeans(nodes, {{0, 0}, {0, 0}});
    const int first = static_cast<int>(std::count(uav.begin(), uav.end(), 0));
    EXPECT_TRUE(first == 4 || first == 5) << "trial " << trial;
    const double spread = partition_spread_m2(nodes, uav, 2);
    const double best = best_balanced_spread(nodes);
    EXPECT_GE(spread, best * (1 - 1e-12));
    optimal += spread <= best * (1 + 1e-9);
    worst_ratio = std::max(worst_ratio, spread / best);
  }
  EXPECT_GE(optimal, 27) << "of 30";
  EXPECT_LT(worst_ratio, 1.15);
}

TEST(Partition, PartsAreBalancedForAnyK) {
  Rng rng(5);
  for (int k = 1; k <= 7; ++k) {
    const DecisionProblem::Config config = test::random_grid_problem(rng, 23, 10);
    std::vector<Position> nodes;
    for (const NodeSite& site : config.nodes) nodes.push_back(site.position_m);
    for (auto split : {&partition_kmeans, &partition_sectors}) {
      const std::vector<int> uav = (*split)(nodes, std::vector<Position>(k, Position{0, 0}));
      for (int u = 0; u < k; ++u) {
        const auto size = std::count(uav.begin(), uav.end(), u);
        EXPECT_TRUE(size == 23 / k || size == 23 / k + 1) << "K " << k << " uav " << u << ": " << size;
      }
    }
  }
  EXPECT_THROW(partition_kmeans({{0, 0}}, {{0, 0}, {1, 1}}), std::invalid_argument);
}

// ---- the claim board -----------------------------------------------------------------------------------

TEST(ClaimBoard, ClaimsAreExclusiveAndViewsHideThem) {
  DecisionProblem::Config config;
  for (int i = 0; i < 4; ++i) config.nodes.push_back({Position{10.0 * i, 5.0}, i + 1, {}});
  const DecisionProblem problem(config);
  ClaimBoard board({1, 2, 3, 4}, 2);
  EXPECT_EQ(board.pool_priority_sum(), 10);
  board.claim(0, 2);
  EXPECT_THROW(board.claim(1, 2), std::logic_error);  // no two UAVs claim one node
  State view;
  board.view(problem, 1, 0, 3.5, view);
  EXPECT_EQ(view.priority, (std::vector<std::uint8_t>{1, 2, 0, 4}));
  EXPECT_EQ(view.priority_sum, 7);
  EXPECT_EQ(view.waiting_count, 3);
  EXPECT_EQ(view.time_s, 3.5);
  EXPECT_EQ(view.key, problem.initial_state(std::vector<int>{1, 2, 0, 4}).key);
  EXPECT_EQ(board.pool_priority_sum(), 10);  // a claimed node still waits for its service
  board.finish(0, 2);
  EXPECT_EQ(board.pool_priority_sum(), 7);
  EXPECT_THROW(board.finish(0, 2), std::logic_error);  // done at most once
  EXPECT_THROW(board.finish(1, 0), std::logic_error);  // only by its claimant
  EXPECT_TRUE(board.try_claim(1, 3));
  EXPECT_FALSE(board.try_claim(0, 3));
  board.release(1, 3);
  EXPECT_TRUE(board.visible(0, 3));
}

TEST(ClaimBoard, PartsAreVisibleToTheirOwnersOnly) {
  DecisionProblem::Config config;
  for (int i = 0; i < 3; ++i) config.nodes.push_back({Position{10.0 * i, 5.0}, 1, {}});
  const DecisionProblem problem(config);
  ClaimBoard board({1, 1, 1}, 2, {1, 0, 1});
  State view;
  board.view(problem, 0, 0, 0.0, view);
  EXPECT_EQ(view.priority, (std::vector<std::uint8_t>{0, 1, 0}));
  EXPECT_THROW(board.claim(0, 0), std::logic_error);
  EXPECT_TRUE(board.any_visible(1));
}
