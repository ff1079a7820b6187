#pragma once
// The random channel (uavsim's extension of the a2g model, [radio] los, shadowing_db, fading): what one
// upload's link really gives, and what a planner can expect of it. The mean channel (model/channel.hpp) is
// what every link had before; each key below draws a part of it instead, per upload:
//
//   line of sight  los = random: the upload draws LoS with probability P_LoS(theta), theta the elevation at
//                  the UAV's position when the upload starts, and its excess loss is eta_LoS or eta_NLoS
//                  (los = mean: P_LoS eta_LoS + (1 - P_LoS) eta_NLoS, the mean path loss of channel.hpp)
//   shadowing      PL_dB gains X ~ N(0, sigma^2), sigma = shadowing_db, drawn once per upload
//   fading         block fading: the power gain g is constant over a block of coherence_s from the upload's
//                  start and independent across blocks and uploads, E[g] = 1:
//                    rayleigh  g ~ Exp(1)
//                    rician    g = |h|^2, h = sqrt(K / (K + 1)) + CN(0, 1 / (K + 1)), K = 10^(rician_k_db / 10)
//                              (with los = random, an NLoS upload is Rayleigh)
//                  and the rate within block k is B log2(1 + rho g_k), rho the upload's mean SNR (linear).
//
// An upload of D bytes over a route of latency L starts delivering at L (SimGrid's CM02: the latency first,
// then the bandwidth) and ends when the blocks' rates have carried 8 D bits.
//
// What a planner expects (the decision problem's service time): the time to deliver D bits at mean SNR
// rho tends, over many blocks, to 8 D / (B C(rho)) with C the ergodic spectral efficiency (renewal theory):
//
//   C(rho) = log2(1 + rho)                                no fading
//   C(rho) = e^(1/rho) E1(1/rho) / ln 2                   Rayleigh (E1 the exponential integral)
//   C(rho) = (1 / ln 2) int_0^inf (e^-s / s) (1 - M(rho s)) ds,   M(t) = (K + 1) / (K + 1 + t) e^(-K t / (K + 1 + t))
//                                                         Rician: M is the moment generating function
//                                                         E[e^(-t g)], and ln(1 + x) = int (1 - e^(-x s)) e^-s / s ds
//
// and over the LoS state and the shadowing the expected time of an upload is
//
//   E[T] = L + 8 D E[1 / (B C(rho_state 10^(-X / 10)))],  the expectation over LoS (P_LoS, or the mean) and X
//
// (Gauss-Hermite quadrature over X). So the decision problem keeps its upload model t = L + 8 D / rate with
// the time-equivalent rate 1 / E[1 / (B C)], and with none of the keys set that rate is exactly the mean
// channel's: every output stays what it was.
//
// The draws: counter-based, so that each is a pure function of (the scenario's seed, its stream, the UAV,
// the upload's number in its world, the block): the simulation and the engine-free model draw the same
// channel for the same upload, and adding a key moves no other key's draws (each has a stream of its own).

#include <cstdint>
#include <string>

#include "uavsim/model/channel.hpp"

namespace uavsim {

/// The ergodic spectral efficiency of Rayleigh fading at mean SNR `snr` (linear): e^(1/snr) E1(1/snr) / ln 2,
/// bit/s/Hz.
double rayleigh_ergodic_bps_per_hz(double snr);
/// The ergodic spectral efficiency of Rician fading with factor `k_factor` (linear, 0: Rayleigh) at mean SNR
/// `snr`, bit/s/Hz: the MGF integral above by the trapezoidal rule in log s.
double rician_ergodic_bps_per_hz(double snr, double k_factor);
/// e^x E1(x) for x > 0 (series below 1, continued fraction above): finite where e^x alone overflows.
double scaled_exponential_integral_e1(double x);

/// The ergodic spectral efficiency C(snr) of `fading` (Rician with `k_factor`, linear), bit/s/Hz.
double ergodic_bps_per_hz(double snr, Fading fading, double k_factor);

/// The time-equivalent rate of an upload from a node `horizontal_m` from the point below the UAV: 1 / E[1 /
/// (B C)] over the LoS state, the shadowing and the fading, bit/s; exactly channel.rate_bps() when
/// nothing is drawn. What the decision problem's service time uses.
double expected_rate_bps(const Channel& channel, double horizontal_m);

/// What one upload's link is, drawn when it starts.
struct UploadChannel {
  int los = -1;         ///< 1: line of sight, 0: none, -1: the mean path loss (los = mean)
  double snr = 0.0;     ///< the upload's mean SNR (linear), with its LoS state and shadowing
  bool fading = false;  ///< whether the rate changes block by block
  Fading fading_model = Fading::none;  ///< this upload's (rician becomes rayleigh for NLoS uploads)
  double rate_bps = 0.0;  ///< without fading: the upload's one rate
};

/// The draws of one UAV's uploads (a fleet's UAVs each have their own). Cheap to copy.
class ChannelDraws {
 public:
  /// The draws of `channel` (its randomness and seed) for UAV `uav` (0-based).
  ChannelDraws(const Channel& channel, int uav);

  /// Upload number `upload` (0-based, counted by its world) of a node `horizontal_m` from the point below the
  /// UAV when it starts.
  UploadChannel draw(std::uint64_t upload, double horizontal_m) const;
  /// The rate of block `block` (0-based from the upload's start) of upload `upload`, bit/s.
  double block_rate_bps(const UploadChannel& link, std::uint64_t upload, std::uint64_t block) const;
  /// The block length, s.
  double coherence_s() const { return channel_.randomness.coherence_s; }

  /// From the upload's start, when an upload of `bytes` over `link` with latency `latency_s` ends: the
  /// latency, then the blocks' rates until 8 bytes bits are through. Infinity if it would end after
  /// `limit_s` (the UAV gives up there).
  double delivery_time_s(const UploadChannel& link, std::uint64_t upload, double bytes, double latency_s,
                         double limit_s) const;

  /// The fading power gain of block `block` of upload `upload` under `model` (E[g] = 1).
  double fading_gain(Fading model, std::uint64_t upload, std::uint64_t block) const;

 private:
  Channel channel_;
  double k_factor_ = 0.0;        // linear
  std::uint64_t los_key_ = 0;    // a stream per key and UAV
  std::uint64_t shadowing_key_ = 0;
  std::uint64_t fading_key_ = 0;
};

/// A uniform draw in [0, 1) that is a pure function of its three words (SplitMix64's finaliser, chained).
double counter_uniform01(std::uint64_t key, std::uint64_t a, std::uint64_t b);
/// The key of stream `name` of a run seeded with `seed`, for UAV `uav`.
std::uint64_t stream_key(std::uint64_t seed, const std::string& name, int uav);

}  // namespace uavsim
