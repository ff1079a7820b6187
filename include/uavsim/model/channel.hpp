#pragma once
// The radio channel between a node on the ground and the UAV above it: what rate an upload gets. Two
// models, chosen by [radio] model:
//
// - fixed (the default, the paper's reproduction): every node's uplink has the rate `rate_bps`, wherever
//   the UAV is.
// - a2g: the air-to-ground path loss of Al-Hourani, Kandeepan and Lardner, "Optimal LAP altitude for
//   maximum coverage", IEEE Wireless Communications Letters 3(6), 2014, then Shannon's rate over the band:
//
//     theta  = (180 / pi) atan(h / r)                          elevation angle, degrees (90 right above)
//     P_LoS  = 1 / (1 + a exp(-b (theta - a)))                 a, b of the environment (theta in degrees)
//     PL_dB  = 20 log10(4 pi f d / c) + P_LoS eta_LoS + (1 - P_LoS) eta_NLoS,   d = sqrt(r^2 + h^2)
//     SNR_dB = P_tx_dBm - PL_dB - (N0_dBm/Hz + 10 log10 B)
//     rate   = B log2(1 + 10^(SNR_dB / 10))                    bit/s
//
//   with r the horizontal distance from the node to the point below the UAV, h the UAV's altitude, f the
//   carrier frequency, c the speed of light, B the bandwidth, P_tx the node's transmit power and N0 the
//   noise power spectral density. eta_LoS and eta_NLoS are mean excess losses in dB, added to the free-space
//   loss as they are (a common slip is to convert them, or to feed the sigmoid radians).
//
// The channel is model, not simulation: these are pure functions of the geometry and the parameters. The
// decision problem's service times (NodeService) and the SimGrid links' bandwidths (src/sim/platform.cpp)
// both come from them, so planners and the simulation see the same rates.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

namespace uavsim {

/// The urban environments of Al-Hourani et al. (2014), Table I of their letter.
enum class A2gEnvironment { suburban, urban, dense_urban, high_rise };

/// The parameters of an environment: the sigmoid's a and b, and the mean excess losses (dB).
struct A2gEnvironmentParams {
  double a = 0.0;            ///< sigmoid offset (degrees)
  double b = 0.0;            ///< sigmoid slope (1/degree)
  double eta_los_db = 0.0;   ///< mean excess loss of a line-of-sight path, dB
  double eta_nlos_db = 0.0;  ///< mean excess loss of a non-line-of-sight path, dB
};

/// (a, b, eta_LoS, eta_NLoS) of `environment`: suburban (4.88, 0.43, 0.1, 21), urban (9.61, 0.16, 1.0, 20),
/// dense urban (12.08, 0.11, 1.6, 23), high-rise urban (27.23, 0.08, 2.3, 34).
inline A2gEnvironmentParams a2g_environment_params(A2gEnvironment environment) {
  switch (environment) {
    case A2gEnvironment::suburban: return {4.88, 0.43, 0.1, 21.0};
    case A2gEnvironment::urban: return {9.61, 0.16, 1.0, 20.0};
    case A2gEnvironment::dense_urban: return {12.08, 0.11, 1.6, 23.0};
    case A2gEnvironment::high_rise: return {27.23, 0.08, 2.3, 34.0};
  }
  return {};
}

/// The scenario key's name of `environment`: suburban, urban, dense-urban, high-rise.
inline const char* a2g_environment_name(A2gEnvironment environment) {
  switch (environment) {
    case A2gEnvironment::suburban: return "suburban";
    case A2gEnvironment::urban: return "urban";
    case A2gEnvironment::dense_urban: return "dense-urban";
    case A2gEnvironment::high_rise: return "high-rise";
  }
  return "";
}

/// The air-to-ground link's parameters ([radio] of a scenario with model = a2g).
struct A2gParams {
  A2gEnvironment environment = A2gEnvironment::urban;  ///< sets a, b, eta_LoS, eta_NLoS
  double frequency_hz = 2e9;        ///< carrier frequency f
  double bandwidth_hz = 1e6;        ///< B
  double tx_power_dbm = 20.0;       ///< the node's transmit power
  double noise_dbm_per_hz = -174.0; ///< N0: thermal noise at 290 K
};

/// The speed of light, m/s.
inline constexpr double kSpeedOfLightMps = 299792458.0;

/// The elevation angle in degrees of a UAV at `altitude_m` seen from a node `horizontal_m` away from the
/// point below it: 90 right below.
inline double elevation_deg(double horizontal_m, double altitude_m) {
  return std::atan2(altitude_m, horizontal_m) * 180.0 / std::numbers::pi;
}

/// P_LoS = 1 / (1 + a exp(-b (theta - a))), theta in degrees.
inline double los_probability(const A2gEnvironmentParams& env, double elevation_deg) {
  return 1.0 / (1.0 + env.a * std::exp(-env.b * (elevation_deg - env.a)));
}

/// The free-space path loss 20 log10(4 pi f d / c) in dB over `distance_m`.
inline double free_space_loss_db(double frequency_hz, double distance_m) {
  return 20.0 * std::log10(4.0 * std::numbers::pi * frequency_hz * distance_m / kSpeedOfLightMps);
}

/// The mean path loss in dB: free space over the 3-D distance plus P_LoS eta_LoS + (1 - P_LoS) eta_NLoS.
inline double a2g_path_loss_db(const A2gParams& p, double horizontal_m, double altitude_m) {
  const A2gEnvironmentParams env = a2g_environment_params(p.environment);
  const double los = los_probability(env, elevation_deg(horizontal_m, altitude_m));
  return free_space_loss_db(p.frequency_hz, std::hypot(horizontal_m, altitude_m)) + los * env.eta_los_db +
         (1.0 - los) * env.eta_nlos_db;
}

/// The path loss in dB of a link whose line-of-sight state is known: free space plus eta_LoS (`los`) or
/// eta_NLoS (the random channel's draw; model/random_channel.hpp).
inline double a2g_path_loss_db(const A2gParams& p, double horizontal_m, double altitude_m, bool los) {
  const A2gEnvironmentParams env = a2g_environment_params(p.environment);
  return free_space_loss_db(p.frequency_hz, std::hypot(horizontal_m, altitude_m)) +
         (los ? env.eta_los_db : env.eta_nlos_db);
}

/// The noise power over the band, dBm: N0 + 10 log10 B.
inline double a2g_noise_dbm(const A2gParams& p) { return p.noise_dbm_per_hz + 10.0 * std::log10(p.bandwidth_hz); }

/// SNR_dB = P_tx - PL - (N0 + 10 log10 B).
inline double a2g_snr_db(const A2gParams& p, double horizontal_m, double altitude_m) {
  return p.tx_power_dbm - a2g_path_loss_db(p, horizontal_m, altitude_m) - a2g_noise_dbm(p);
}

/// Shannon's rate B log2(1 + 10^(SNR_dB / 10)), bit/s.
inline double a2g_rate_bps(const A2gParams& p, double horizontal_m, double altitude_m) {
  return p.bandwidth_hz * std::log2(1.0 + std::pow(10.0, a2g_snr_db(p, horizontal_m, altitude_m) / 10.0));
}

/// Which radio model a scenario uses.
enum class RadioModel { fixed, a2g };

/// How an upload's line-of-sight state is set ([radio] los): the mean excess loss, or a draw per upload.
enum class LosDraw { mean, random };
/// Small-scale fading over blocks of an upload ([radio] fading).
enum class Fading { none, rayleigh, rician };

/// What of the a2g channel is drawn per upload rather than taken as its mean (model/random_channel.hpp has
/// the formulas). The defaults draw nothing: the mean channel.
struct ChannelRandomness {
  LosDraw los = LosDraw::mean;  ///< random: LoS with probability P_LoS(theta) per upload
  double shadowing_db = 0.0;    ///< sigma of the log-normal shadowing, dB, drawn once per upload
  Fading fading = Fading::none; ///< block fading of the power gain
  double rician_k_db = 10.0;    ///< the Rician K factor, dB
  double coherence_s = 0.05;    ///< the fading block, s

  /// Whether anything is drawn: otherwise every upload sees the mean channel.
  bool any() const { return los == LosDraw::random || shadowing_db > 0.0 || fading != Fading::none; }
};

/// A node's uplink rate as a function of where the UAV hovers: fixed, or the a2g channel at an altitude.
struct Channel {
  RadioModel model = RadioModel::fixed;  ///< fixed: `fixed_rate_bps` everywhere
  double fixed_rate_bps = 250000.0;      ///< the fixed model's rate
  A2gParams a2g;                         ///< the a2g model's link
  double altitude_m = 0.0;               ///< the UAV's (level flight)
  ChannelRandomness randomness;          ///< a2g only: what each upload draws (nothing by default)
  std::uint64_t seed = 1;                ///< the scenario's: the random channel's draws come from it

  /// Whether uploads draw their channel (model/random_channel.hpp) instead of the mean rate.
  bool random() const { return model == RadioModel::a2g && randomness.any(); }

  /// The rate of a node `horizontal_m` away from the point below the UAV.
  double rate_bps(double horizontal_m) const {
    return model == RadioModel::fixed ? fixed_rate_bps : a2g_rate_bps(a2g, horizontal_m, altitude_m);
  }
  /// The rate of the node right below the UAV: what a hover over it gives its upload.
  double rate_below_bps() const { return rate_bps(0.0); }
};

}  // namespace uavsim
