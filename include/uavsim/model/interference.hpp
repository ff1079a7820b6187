#pragma once
// Co-channel interference between the UAVs of a fleet (uavsim's extension, [radio] channels = C >= 1, a2g
// only). UAV k (1-based) receives on channel (k - 1) mod C. While node i uploads to UAV k, which hovers over
// node i, every other node j uploading at the same time to another UAV on the same channel interferes:
//
//   S      = P_tx - PL(0)                     dBm, the node below (the mean path loss, channel.hpp)
//   I_j    = P_tx - PL(r_jk)                  dBm, r_jk the horizontal distance from node j to UAV k
//   SINR_k = S / (N + sum_j I_j)              in mW, N the noise over the band (N0 + 10 log10 B)
//   rate_k = B log2(1 + SINR_k)
//
// The rates change whenever an upload starts or ends; between those instants they are constant. Without
// interferers this is the channel's rate right below the UAV. channels = 0 (the default) gives every UAV a
// channel of its own: no interference, as before.

#include <cmath>
#include <vector>

#include "uavsim/model/channel.hpp"
#include "uavsim/model/geometry.hpp"

namespace uavsim {

/// An upload under way: the node, where it stands, and the channel of the UAV over it.
struct ActiveUpload {
  int node = 0;         ///< 0-based
  Position node_m;      ///< the node's position (the UAV hovers right above it)
  int channel = 0;      ///< the receiving UAV's channel
};

/// The rate of each upload of `uploads`, bit/s, with the co-channel interference of the others (in order).
inline std::vector<double> interfered_rates_bps(const Channel& channel, const std::vector<ActiveUpload>& uploads) {
  const A2gParams& p = channel.a2g;
  const double noise_mw = std::pow(10.0, a2g_noise_dbm(p) / 10.0);
  auto received_mw = [&](double horizontal_m) {
    return std::pow(10.0, (p.tx_power_dbm - a2g_path_loss_db(p, horizontal_m, channel.altitude_m)) / 10.0);
  };
  const double signal_mw = received_mw(0.0);
  std::vector<double> rates(uploads.size());
  for (std::size_t k = 0; k < uploads.size(); ++k) {
    double interference_mw = 0.0;
    for (std::size_t j = 0; j < uploads.size(); ++j) {
      if (j == k || uploads[j].channel != uploads[k].channel) continue;
      interference_mw += received_mw(distance_m(uploads[j].node_m, uploads[k].node_m));
    }
    // Alone on its channel, the mean channel's rate right below, to the bit.
    rates[k] = interference_mw == 0.0 ? channel.rate_below_bps()
                                      : p.bandwidth_hz * std::log2(1.0 + signal_mw / (noise_mw + interference_mw));
  }
  return rates;
}

}  // namespace uavsim
