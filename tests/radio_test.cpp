// The random channel (model/random_channel.hpp) against values derived without it: the test's own Monte
// Carlo (std:: distributions, which the model does not use), its own numerical integrals, and the closed
// forms worked out by hand.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "uavsim/model/channel.hpp"
#include "uavsim/model/decision_problem.hpp"
#include "uavsim/model/in_flight.hpp"
#include "uavsim/model/random_channel.hpp"

using namespace uavsim;

namespace {

/// The a2g channel at 100 m with `randomness`; high-rise, where P_LoS right above a node is 0.848.
Channel a2g_channel(ChannelRandomness randomness, A2gEnvironment environment = A2gEnvironment::urban) {
  Channel c;
  c.model = RadioModel::a2g;
  c.a2g.environment = environment;
  c.altitude_m = 100.0;
  c.randomness = randomness;
  c.seed = 7;
  return c;
}

/// E[log2(1 + rho g)] for g ~ Exp(1) by Simpson's rule on [0, 60] (the density e^-g is below 1e-26 beyond).
double rayleigh_by_simpson(double snr) {
  const int n = 200000;
  const double h = 60.0 / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double g = i * h;
    const double f = std::log2(1.0 + snr * g) * std::exp(-g);
    sum += (i == 0 || i == n) ? f : (i % 2 == 1 ? 4.0 * f : 2.0 * f);
  }
  return sum * h / 3.0;
}

/// E[log2(1 + rho |h|^2)] by Monte Carlo, h = sqrt(K / (K + 1)) + CN(0, 1 / (K + 1)): the mean and its
/// standard error.
std::pair<double, double> rician_by_monte_carlo(double snr, double k, int samples) {
  std::mt19937_64 engine(12345);
  std::normal_distribution<double> normal(0.0, std::sqrt(1.0 / (2.0 * (k + 1.0))));
  const double mu = std::sqrt(k / (k + 1.0));
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < samples; ++i) {
    const double re = mu + normal(engine), im = normal(engine);
    const double c = std::log2(1.0 + snr * (re * re + im * im));
    sum += c;
    sum2 += c * c;
  }
  const double mean = sum / samples;
  return {mean, std::sqrt((sum2 / samples - mean * mean) / samples)};
}

}  // namespace

TEST(RandomChannel, ExponentialIntegralMatchesItsSeriesAndAsymptotics) {
  // E1(1) = 0.219383934395520 (Abramowitz and Stegun, Table 5.1), so e E1(1) = 0.596347362323194.
  EXPECT_NEAR(scaled_exponential_integral_e1(1.0), 0.596347362323194, 1e-13);
  // E1(0.5) = 0.559773594776161 (the same table).
  EXPECT_NEAR(scaled_exponential_integral_e1(0.5), std::exp(0.5) * 0.559773594776161, 1e-12);
  // x e^x E1(x) ~ sum_k (-1)^k k! / x^k for large x (the asymptotic series, to k = 5: error below 720 / x^6).
  const double x = 400.0;
  EXPECT_NEAR(x * scaled_exponential_integral_e1(x),
              1.0 - 1.0 / x + 2.0 / std::pow(x, 2) - 6.0 / std::pow(x, 3) + 24.0 / std::pow(x, 4) - 120.0 / std::pow(x, 5),
              1e-12);
}

TEST(RandomChannel, RayleighErgodicRateIsTheClosedFormAndTheIntegral) {
  // The radio notes' anchor: at 14.5 dB (rho = 28.4), 4.19 bit/s/Hz against log2(1 + rho) = 4.88.
  EXPECT_NEAR(rayleigh_ergodic_bps_per_hz(28.4), 4.19, 0.005);
  for (double snr : {0.05, 1.0, 28.4, 1000.0}) {
    const double by_simpson = rayleigh_by_simpson(snr);
    EXPECT_NEAR(rayleigh_ergodic_bps_per_hz(snr), by_simpson, 1e-6 * by_simpson) << snr;
    // The Rician quadrature with K = 0 is Rayleigh: two methods, one value.
    EXPECT_NEAR(rician_ergodic_bps_per_hz(snr, 0.0), by_simpson, 1e-6 * by_simpson) << snr;
  }
}

TEST(RandomChannel, RicianErgodicRateMatchesMonteCarlo) {
  for (double k_db : {0.0, 10.0, 20.0}) {
    const double k = std::pow(10.0, k_db / 10.0);
    for (double snr : {0.5, 28.4}) {
      const auto [mean, error] = rician_by_monte_carlo(snr, k, 400000);
      EXPECT_NEAR(rician_ergodic_bps_per_hz(snr, k), mean, 4.0 * error + 1e-9) << k_db << " dB, snr " << snr;
    }
  }
  // A large K tends to no fading (Jensen: always below it).
  EXPECT_LT(rician_ergodic_bps_per_hz(28.4, 1e4), std::log2(1.0 + 28.4));
  EXPECT_NEAR(rician_ergodic_bps_per_hz(28.4, 1e4), std::log2(1.0 + 28.4), 1e-3);
}

TEST(RandomChannel, FadingGainsHaveUnitMeanAndTheirLaw) {
  const ChannelDraws draws(a2g_channel({LosDraw::mean, 0.0, Fading::rayleigh, 10.0, 0.05}), 0);
  const int n = 200000;
  double rayleigh = 0.0, rician = 0.0, rician2 = 0.0;
  for (int i = 0; i < n; ++i) {
    rayleigh += draws.fading_gain(Fading::rayleigh, 3, i);
    const double g = draws.fading_gain(Fading::rician, 3, i);
    rician += g;
    rician2 += g * g;
  }
  // Exp(1): mean 1, sd 1; Rician K = 10: E[g] = 1, E[g^2] = (K^2 + 4 K + 2) / (K + 1)^2 = 142 / 121.
  EXPECT_NEAR(rayleigh / n, 1.0, 4.0 / std::sqrt(n));
  EXPECT_NEAR(rician / n, 1.0, 4.0 * std::sqrt(142.0 / 121.0 - 1.0) / std::sqrt(n));
  EXPECT_NEAR(rician2 / n, 142.0 / 121.0, 0.01);
}

// The floor: over uploads of many blocks, the mean hover is within 1% of data x 8 / (B x ergodic rate),
// the ergodic rate computed here without the model (Simpson for Rayleigh, Monte Carlo for Rician).
TEST(RandomChannel, MeanUploadOverManyBlocksIsDataOverTheErgodicRate) {
  for (Fading fading : {Fading::rayleigh, Fading::rician}) {
    const Channel channel = a2g_channel({LosDraw::mean, 0.0, fading, 10.0, 0.01});
    const ChannelDraws draws(channel, 0);
    const double snr = std::pow(10.0, a2g_snr_db(channel.a2g, 0.0, 100.0) / 10.0);
    const double efficiency =
        fading == Fading::rayleigh ? rayleigh_by_simpson(snr) : rician_by_monte_carlo(snr, 10.0, 400000).first;
    const double bytes = 4e6;  // 32 Mbit at about 18 Mbit/s: some 180 blocks of 0.01 s an upload
    const int uploads = 400;
    double sum_s = 0.0;
    for (int u = 0; u < uploads; ++u) {
      const UploadChannel link = draws.draw(u, 0.0);
      ASSERT_TRUE(link.fading);
      EXPECT_DOUBLE_EQ(link.snr, snr);
      sum_s += draws.delivery_time_s(link, u, bytes, 0.0, INFINITY);
    }
    const double expected_s = 8.0 * bytes / (channel.a2g.bandwidth_hz * efficiency);
    EXPECT_NEAR(sum_s / uploads, expected_s, 0.01 * expected_s) << static_cast<int>(fading);
    // And the decision problem's prediction is that same time.
    EXPECT_NEAR(8.0 * bytes / expected_rate_bps(channel, 0.0), expected_s, 1e-3 * expected_s);
  }
}

// Blocks by hand: a latency that ends inside block 1, then the rates of blocks 1, 2, ... until the bits
// are through.
TEST(RandomChannel, DeliveryWalksTheBlocksAfterTheLatency) {
  const ChannelDraws draws(a2g_channel({LosDraw::mean, 0.0, Fading::rayleigh, 10.0, 0.1}), 0);
  const UploadChannel link = draws.draw(11, 0.0);
  const double r1 = draws.block_rate_bps(link, 11, 1), r2 = draws.block_rate_bps(link, 11, 2);
  const double r3 = draws.block_rate_bps(link, 11, 3);
  // Latency 0.15 s: 0.05 s of block 1, all of block 2, then 0.04 s into block 3.
  const double bits = r1 * 0.05 + r2 * 0.1 + r3 * 0.04;
  EXPECT_NEAR(draws.delivery_time_s(link, 11, bits / 8.0, 0.15, INFINITY), 0.34, 1e-12);
  EXPECT_TRUE(std::isinf(draws.delivery_time_s(link, 11, bits / 8.0, 0.15, 0.3)));  // beyond the limit
  EXPECT_DOUBLE_EQ(draws.delivery_time_s(link, 11, 0.0, 0.15, INFINITY), 0.15);   // no data: the latency
  // Each block's rate is B log2(1 + rho g).
  EXPECT_DOUBLE_EQ(r2, 1e6 * std::log2(1.0 + link.snr * draws.fading_gain(Fading::rayleigh, 11, 2)));
}

// Random LoS: the share of LoS uploads is P_LoS(theta) within binomial error, at several elevations.
TEST(RandomChannel, LineOfSightShareIsItsProbability) {
  const Channel channel = a2g_channel({LosDraw::random, 0.0, Fading::none, 10.0, 0.05}, A2gEnvironment::high_rise);
  const ChannelDraws draws(channel, 2);
  // By hand: theta = 90 deg right above; P = 1 / (1 + 27.23 exp(-0.08 (90 - 27.23))) = 0.8479.
  const double above = 1.0 / (1.0 + 27.23 * std::exp(-0.08 * (90.0 - 27.23)));
  EXPECT_NEAR(los_probability(a2g_environment_params(A2gEnvironment::high_rise), 90.0), above, 1e-12);
  double expected = 0.0;
  int los = 0;
  const int n = 20000;
  for (int u = 0; u < n; ++u) {
    const double horizontal_m = 40.0 * (u % 5);  // 90, 68, 51, 40 and 32 degrees
    const double theta_deg = std::atan2(100.0, horizontal_m) * 180.0 / std::numbers::pi;
    expected += 1.0 / (1.0 + 27.23 * std::exp(-0.08 * (theta_deg - 27.23)));
    const UploadChannel link = draws.draw(u, horizontal_m);
    ASSERT_TRUE(link.los == 0 || link.los == 1);
    los += link.los;
    // Its SNR is the free-space loss plus eta_LoS (2.3 dB) or eta_NLoS (34 dB), by hand.
    const double d_m = std::hypot(horizontal_m, 100.0);
    const double loss_db = 20.0 * std::log10(4.0 * std::numbers::pi * 2e9 * d_m / 299792458.0) + (link.los ? 2.3 : 34.0);
    EXPECT_NEAR(10.0 * std::log10(link.snr), 20.0 - loss_db + 174.0 - 60.0, 1e-9);
  }
  // The variance of a sum of independent Bernoullis is at most n / 4.
  EXPECT_NEAR(los, expected, 4.0 * std::sqrt(n / 4.0));
}

// The expected time over the LoS state and the shadowing (no fading) against the test's own draws.
TEST(RandomChannel, ExpectedUploadTimeOverLosAndShadowingMatchesMonteCarlo) {
  const Channel channel = a2g_channel({LosDraw::random, 8.0, Fading::none, 10.0, 0.05}, A2gEnvironment::high_rise);
  const A2gEnvironmentParams env = a2g_environment_params(A2gEnvironment::high_rise);
  const double p_los = los_probability(env, 90.0);
  const double fspl_db = 20.0 * std::log10(4.0 * std::numbers::pi * 2e9 * 100.0 / 299792458.0);
  std::mt19937_64 engine(99);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> shadow(0.0, 8.0);
  const int n = 400000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double loss_db = fspl_db + (uniform(engine) < p_los ? env.eta_los_db : env.eta_nlos_db) + shadow(engine);
    const double snr = std::pow(10.0, (20.0 - loss_db + 174.0 - 60.0) / 10.0);
    const double seconds_per_bit = 1.0 / (1e6 * std::log2(1.0 + snr));
    sum += seconds_per_bit;
    sum2 += seconds_per_bit * seconds_per_bit;
  }
  const double mean = sum / n, error = std::sqrt((sum2 / n - mean * mean) / n);
  EXPECT_NEAR(1.0 / expected_rate_bps(channel, 0.0), mean, 4.0 * error);
  // The model's own draws agree too.
  const ChannelDraws draws(channel, 0);
  double drawn = 0.0;
  for (int u = 0; u < n; ++u) drawn += 1.0 / draws.draw(u, 0.0).rate_bps;
  EXPECT_NEAR(drawn / n, mean, 8.0 * error);
}

TEST(RandomChannel, NothingDrawnIsTheMeanChannelExactly) {
  const Channel channel = a2g_channel({});
  EXPECT_FALSE(channel.random());
  EXPECT_EQ(expected_rate_bps(channel, 0.0), channel.rate_below_bps());
  EXPECT_EQ(expected_rate_bps(channel, 35.0), channel.rate_bps(35.0));
  Channel fixed;
  fixed.randomness.fading = Fading::rayleigh;
  EXPECT_FALSE(fixed.random());  // the fixed model has no SNR: the reader refuses this, the model ignores it
}

TEST(RandomChannel, DrawsArePureFunctionsOfTheirStreams) {
  const ChannelDraws a(a2g_channel({LosDraw::random, 6.0, Fading::rician, 10.0, 0.05}), 0);
  const ChannelDraws b(a2g_channel({LosDraw::random, 6.0, Fading::rician, 10.0, 0.05}), 0);
  const ChannelDraws other_uav(a2g_channel({LosDraw::random, 6.0, Fading::rician, 10.0, 0.05}), 1);
  // Shadowing on or off leaves the LoS draws as they were (a stream each).
  const ChannelDraws no_shadow(a2g_channel({LosDraw::random, 0.0, Fading::rician, 10.0, 0.05}), 0);
  int same_as_other_uav = 0;
  for (int u = 0; u < 200; ++u) {
    EXPECT_EQ(a.draw(u, 30.0).snr, b.draw(u, 30.0).snr);
    EXPECT_EQ(a.draw(u, 30.0).los, no_shadow.draw(u, 30.0).los);
    EXPECT_EQ(a.fading_gain(Fading::rician, u, 5), no_shadow.fading_gain(Fading::rician, u, 5));
    same_as_other_uav += a.draw(u, 30.0).snr == other_uav.draw(u, 30.0).snr;
  }
  EXPECT_LT(same_as_other_uav, 5);
}

// Collection in flight by hand: a flight of 100 m at 10 m/s, range 30 m, steps of 1 s. The upload starts at
// tau = 7 s (30 m out) and the UAV arrives at 10 s: three steps, their middles 25, 15 and 5 m from the node.
TEST(InFlight, StepsFollowTheUavsPositionByHand) {
  Channel channel = a2g_channel({});
  const InFlightSettings settings{30.0, 1.0};
  const double r25 = a2g_rate_bps(channel.a2g, 25.0, 100.0), r15 = a2g_rate_bps(channel.a2g, 15.0, 100.0);
  const double r5 = a2g_rate_bps(channel.a2g, 5.0, 100.0), r0 = a2g_rate_bps(channel.a2g, 0.0, 100.0);
  // Not through in flight: 1 s at each rate, then the rest right above the node.
  const double bytes = (r25 + r15 + r5) / 8.0 + 1e6;
  InFlightUpload u = in_flight_upload(channel, settings, 100.0, 10.0, bytes, 0.0);
  EXPECT_NEAR(u.lead_s, 3.0, 1e-12);
  EXPECT_NEAR(u.in_flight_bytes, (r25 + r15 + r5) / 8.0, 1e-6);
  EXPECT_NEAR(u.hover_s, 8e6 / r0, 1e-9);
  // Through in flight, half-way into the second step: the leg ends at the node, no hover.
  u = in_flight_upload(channel, settings, 100.0, 10.0, (r25 + 0.5 * r15) / 8.0, 0.0);
  EXPECT_EQ(u.hover_s, 0.0);
  EXPECT_NEAR(u.end_s, 1.5 - 3.0, 1e-9);
  EXPECT_NEAR(u.in_flight_bytes, (r25 + 0.5 * r15) / 8.0, 1e-9);
  // A latency of 0.4 s: nothing flows in the first 0.4 s of the first step.
  u = in_flight_upload(channel, settings, 100.0, 10.0, bytes, 0.4);
  EXPECT_NEAR(u.in_flight_bytes, (0.6 * r25 + r15 + r5) / 8.0, 1e-6);
  EXPECT_NEAR(u.hover_s, (8.0 * bytes - 0.6 * r25 - r15 - r5) / r0, 1e-9);
  // Setting off within range: the upload starts at the departure; 2.5 s of flight, steps cut at arrival.
  const double r20 = a2g_rate_bps(channel.a2g, 20.0, 100.0), r10 = a2g_rate_bps(channel.a2g, 10.0, 100.0);
  const double r2_5 = a2g_rate_bps(channel.a2g, 2.5, 100.0);
  u = in_flight_upload(channel, settings, 25.0, 10.0, 1e7, 0.0);
  EXPECT_NEAR(u.lead_s, 2.5, 1e-12);
  EXPECT_NEAR(u.in_flight_bytes, (r20 + r10 + 0.5 * r2_5) / 8.0, 1e-6);
  EXPECT_NEAR(u.hover_s, (8e7 - r20 - r10 - 0.5 * r2_5) / r0, 1e-9);
}

// The decision problem's leg uses it: shorter hover, same flight, energy P(V) t_f + P(0) t_h.
TEST(InFlight, TheDecisionProblemsLegHoversOnlyForWhatIsLeft) {
  DecisionProblem::Config config;
  config.channel = a2g_channel({});
  config.speed_mps = 10.0;
  NodeSite site;
  site.position_m = {100.0, 0.0};
  site.service.initial_bytes = 2e7;  // 160 Mbit: some 55 of them in the 3 s of flight within range
  site.service.buffer_bytes = 2e7;
  site.service.rate_bps = config.channel.rate_below_bps();
  config.nodes = {site};
  const DecisionProblem hover_only(config);
  config.in_flight = {30.0, 1.0};
  const DecisionProblem in_flight(config);
  const Leg plain = hover_only.leg(hover_only.initial_state(), 0);
  const Leg collecting = in_flight.leg(in_flight.initial_state(), 0);
  const Channel& c = config.channel;
  const double flown_bits = a2g_rate_bps(c.a2g, 25.0, 100.0) + a2g_rate_bps(c.a2g, 15.0, 100.0) + a2g_rate_bps(c.a2g, 5.0, 100.0);
  EXPECT_DOUBLE_EQ(collecting.flight_s, plain.flight_s);
  EXPECT_NEAR(plain.hover_s, 16e7 / c.rate_below_bps(), 1e-9);
  EXPECT_NEAR(collecting.hover_s, (16e7 - flown_bits) / c.rate_below_bps(), 1e-9);
  EXPECT_NEAR(collecting.energy_j, in_flight.flight_power_w() * 10.0 + in_flight.hover_power_w() * collecting.hover_s, 1e-6);
  // Planners see the same leg.
  EXPECT_DOUBLE_EQ(in_flight.leg_at_plan_start(in_flight.initial_state(), 0, 0).hover_s, collecting.hover_s);
}
