// The random channel: the draws of one upload and the expectations planners use (random_channel.hpp has
// the model and its formulas).

#include "uavsim/model/random_channel.hpp"

#include <Eigen/Eigenvalues>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace uavsim {

namespace {

// SplitMix64's finaliser: a bijection of 64-bit words whose outputs pass BigCrush when fed a counter.
std::uint64_t mix64(std::uint64_t z) {
  z ^= z >> 30;
  z *= 0xbf58476d1ce4e5b9ull;
  z ^= z >> 27;
  z *= 0x94d049bb133111ebull;
  z ^= z >> 31;
  return z;
}

// A standard normal from two counter draws (Box-Muller; 1 - u keeps the logarithm finite).
double counter_normal(std::uint64_t key, std::uint64_t a, std::uint64_t b) {
  const double u1 = 1.0 - counter_uniform01(key, a, 2 * b);
  const double u2 = counter_uniform01(key, a, 2 * b + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

// The Gauss-Hermite rule for E[f(Z)], Z ~ N(0, 1): E[f(Z)] ~ sum_i weight_i f(node_i), exact for polynomials
// of degree < 2 n. Nodes and weights from the eigenvalues and eigenvectors of the Jacobi matrix of the
// Hermite polynomials (Golub and Welsch 1969), rescaled from e^(-x^2) to the standard normal.
struct GaussHermite {
  static constexpr int kNodes = 48;
  std::array<double, kNodes> node{};
  std::array<double, kNodes> weight{};

  GaussHermite() {
    Eigen::MatrixXd jacobi = Eigen::MatrixXd::Zero(kNodes, kNodes);
    for (int i = 1; i < kNodes; ++i) {
      jacobi(i, i - 1) = jacobi(i - 1, i) = std::sqrt(i / 2.0);
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(jacobi);
    for (int i = 0; i < kNodes; ++i) {
      node[i] = std::numbers::sqrt2 * solver.eigenvalues()(i);
      const double v0 = solver.eigenvectors()(0, i);
      weight[i] = v0 * v0;  // sqrt(pi) v0^2, over sqrt(pi) for the normal's density
    }
  }
};

const GaussHermite& gauss_hermite() {
  static const GaussHermite rule;
  return rule;
}

double db_to_linear(double db) { return std::pow(10.0, db / 10.0); }

// The mean SNR (dB) of an upload in line-of-sight state `los` (-1: the mean excess loss).
double state_snr_db(const Channel& channel, double horizontal_m, int los) {
  if (los < 0) return a2g_snr_db(channel.a2g, horizontal_m, channel.altitude_m);
  return channel.a2g.tx_power_dbm - a2g_path_loss_db(channel.a2g, horizontal_m, channel.altitude_m, los == 1) -
         a2g_noise_dbm(channel.a2g);
}

// Rician uploads without line of sight fade as Rayleigh (the K factor is the LoS path's).
Fading state_fading(Fading fading, int los) { return fading == Fading::rician && los == 0 ? Fading::rayleigh : fading; }

}  // namespace

double counter_uniform01(std::uint64_t key, std::uint64_t a, std::uint64_t b) {
  std::uint64_t h = mix64(key + 0x9E3779B97F4A7C15ull * (a + 1));
  h = mix64(h ^ (0xD1B54A32D192ED03ull * (b + 1)));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

std::uint64_t stream_key(std::uint64_t seed, const std::string& name, int uav) {
  std::uint64_t hash = 14695981039346656037ull;  // FNV-1a of the stream's name
  for (unsigned char c : name) hash = (hash ^ c) * 1099511628211ull;
  return mix64(mix64(seed ^ hash) + static_cast<std::uint64_t>(uav));
}

double scaled_exponential_integral_e1(double x) {
  if (x < 1.0) {
    // E1(x) = -gamma - ln x - sum_{k >= 1} (-x)^k / (k k!)
    double sum = 0.0, term = 1.0;
    for (int k = 1; k < 60; ++k) {
      term *= -x / k;
      sum += term / k;
      if (std::abs(term) < 1e-18) break;
    }
    return std::exp(x) * (-std::numbers::egamma - std::log(x) - sum);
  }
  // e^x E1(x) = 1 / (x + 1 - 1 / (x + 3 - 4 / (x + 5 - ...))): the continued fraction, by Lentz's method.
  constexpr double kTiny = 1e-300;
  double b = x + 1.0, c = 1.0 / kTiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double a = -static_cast<double>(i) * i;
    b += 2.0;
    d = 1.0 / (a * d + b);
    c = b + a / c;
    const double delta = c * d;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return h;
}

double rayleigh_ergodic_bps_per_hz(double snr) {
  return scaled_exponential_integral_e1(1.0 / snr) / std::numbers::ln2;
}

double rician_ergodic_bps_per_hz(double snr, double k_factor) {
  // ln(1 + rho g) = int_0^inf (1 - e^(-rho g s)) e^-s / s ds, so E[ln(1 + rho g)] = int (1 - M(rho s)) e^-s / s ds
  // with M the MGF of g. With s = e^u the integrand is smooth on the whole line and falls off like e^u on
  // the left and like e^(-e^u) on the right: the trapezoidal rule converges exponentially.
  const double kp1 = k_factor + 1.0;
  auto one_minus_mgf = [&](double t) {
    // 1 - a e^b with a = (K + 1) / (K + 1 + t), b = -K t / (K + 1 + t), without cancellation for small t.
    const double a = kp1 / (kp1 + t);
    return t / (kp1 + t) - a * std::expm1(-k_factor * t / (kp1 + t));
  };
  const double u_min = std::log(1e-18 / snr), u_max = std::log(45.0);
  const int steps = static_cast<int>(std::ceil((u_max - u_min) / 0.02));
  const double h = (u_max - u_min) / steps;
  double sum = 0.0;
  for (int i = 0; i <= steps; ++i) {
    const double s = std::exp(u_min + i * h);
    const double f = std::exp(-s) * one_minus_mgf(snr * s);
    sum += (i == 0 || i == steps) ? 0.5 * f : f;
  }
  return sum * h / std::numbers::ln2;
}

double ergodic_bps_per_hz(double snr, Fading fading, double k_factor) {
  switch (fading) {
    case Fading::none: return std::log2(1.0 + snr);
    case Fading::rayleigh: return rayleigh_ergodic_bps_per_hz(snr);
    case Fading::rician: return rician_ergodic_bps_per_hz(snr, k_factor);
  }
  return std::log2(1.0 + snr);
}

double expected_rate_bps(const Channel& channel, double horizontal_m) {
  if (!channel.random()) return channel.rate_bps(horizontal_m);
  const ChannelRandomness& r = channel.randomness;
  const double k_factor = db_to_linear(r.rician_k_db);
  // E[1 / C] over the shadowing at one LoS state.
  auto mean_inverse_efficiency = [&](int los) {
    const double snr_db = state_snr_db(channel, horizontal_m, los);
    const Fading fading = state_fading(r.fading, los);
    if (!(r.shadowing_db > 0.0)) return 1.0 / ergodic_bps_per_hz(db_to_linear(snr_db), fading, k_factor);
    const GaussHermite& rule = gauss_hermite();
    double sum = 0.0;
    for (int i = 0; i < GaussHermite::kNodes; ++i) {
      // The path loss gains X = sigma Z, so the SNR loses it.
      sum += rule.weight[i] / ergodic_bps_per_hz(db_to_linear(snr_db - r.shadowing_db * rule.node[i]), fading, k_factor);
    }
    return sum;
  };
  double inverse = 0.0;
  if (r.los == LosDraw::random) {
    const double p_los = los_probability(a2g_environment_params(channel.a2g.environment),
                                         elevation_deg(horizontal_m, channel.altitude_m));
    inverse = p_los * mean_inverse_efficiency(1) + (1.0 - p_los) * mean_inverse_efficiency(0);
  } else {
    inverse = mean_inverse_efficiency(-1);
  }
  return channel.a2g.bandwidth_hz / inverse;
}

ChannelDraws::ChannelDraws(const Channel& channel, int uav)
    : channel_(channel), k_factor_(db_to_linear(channel.randomness.rician_k_db)),
      los_key_(stream_key(channel.seed, "radio.los", uav)),
      shadowing_key_(stream_key(channel.seed, "radio.shadowing_db", uav)),
      fading_key_(stream_key(channel.seed, "radio.fading", uav)) {}

UploadChannel ChannelDraws::draw(std::uint64_t upload, double horizontal_m) const {
  const ChannelRandomness& r = channel_.randomness;
  UploadChannel link;
  if (r.los == LosDraw::random) {
    const double p_los = los_probability(a2g_environment_params(channel_.a2g.environment),
                                         elevation_deg(horizontal_m, channel_.altitude_m));
    link.los = counter_uniform01(los_key_, upload, 0) < p_los ? 1 : 0;
  }
  double snr_db = state_snr_db(channel_, horizontal_m, link.los);
  if (r.shadowing_db > 0.0) snr_db -= r.shadowing_db * counter_normal(shadowing_key_, upload, 0);
  link.snr = db_to_linear(snr_db);
  link.fading_model = state_fading(r.fading, link.los);
  link.fading = link.fading_model != Fading::none;
  link.rate_bps = channel_.a2g.bandwidth_hz * std::log2(1.0 + link.snr);
  return link;
}

double ChannelDraws::fading_gain(Fading model, std::uint64_t upload, std::uint64_t block) const {
  if (model == Fading::rayleigh) return -std::log(1.0 - counter_uniform01(fading_key_, upload, block));
  if (model == Fading::rician) {
    // h = sqrt(K / (K + 1)) + CN(0, 1 / (K + 1)): each quadrature component has variance 1 / (2 (K + 1)).
    const double u1 = 1.0 - counter_uniform01(fading_key_, upload, 2 * block);
    const double u2 = counter_uniform01(fading_key_, upload, 2 * block + 1);
    const double radius = std::sqrt(-2.0 * std::log(u1) / (2.0 * (k_factor_ + 1.0)));
    const double in_phase = std::sqrt(k_factor_ / (k_factor_ + 1.0)) + radius * std::cos(2.0 * std::numbers::pi * u2);
    const double quadrature = radius * std::sin(2.0 * std::numbers::pi * u2);
    return in_phase * in_phase + quadrature * quadrature;
  }
  return 1.0;
}

double ChannelDraws::block_rate_bps(const UploadChannel& link, std::uint64_t upload, std::uint64_t block) const {
  if (!link.fading) return link.rate_bps;
  return channel_.a2g.bandwidth_hz * std::log2(1.0 + link.snr * fading_gain(link.fading_model, upload, block));
}

double ChannelDraws::delivery_time_s(const UploadChannel& link, std::uint64_t upload, double bytes, double latency_s,
                                     double limit_s) const {
  constexpr double kNever = std::numeric_limits<double>::infinity();
  double left_bits = bytes > 0.0 ? 8.0 * bytes : 0.0;
  if (!link.fading) {
    const double end_s = (left_bits > 0.0 ? left_bits / link.rate_bps : 0.0) + latency_s;
    return end_s > limit_s ? kNever : end_s;
  }
  const double block_s = coherence_s();
  double t_s = latency_s;
  if (!(left_bits > 0.0)) return t_s > limit_s ? kNever : t_s;
  auto block = static_cast<std::uint64_t>(std::floor(latency_s / block_s));
  for (;;) {
    const double block_end_s = static_cast<double>(block + 1) * block_s;
    const double rate_bps = block_rate_bps(link, upload, block);
    const double capacity_bits = rate_bps * (block_end_s - t_s);
    if (capacity_bits >= left_bits) {
      const double end_s = t_s + left_bits / rate_bps;
      return end_s > limit_s ? kNever : end_s;
    }
    left_bits -= capacity_bits;
    t_s = block_end_s;
    if (t_s > limit_s) return kNever;
    ++block;
  }
}

}  // namespace uavsim
