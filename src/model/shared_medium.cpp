// Water-filling over the phases of concurrent uploads (shared_medium.hpp has the model): in each phase the
// flows still uploading get their max-min fair rates; the phase ends when the first of them is through.

#include "uavsim/model/shared_medium.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <vector>

namespace uavsim {

void shared_upload_ends(std::span<const double> bytes, std::span<const double> rate_bps, double receiver_bps,
                        double latency_s, std::span<double> end_s) {
  assert(bytes.size() == rate_bps.size() && bytes.size() == end_s.size());
  const std::size_t m = bytes.size();
  std::vector<double> left_bits(m);
  std::vector<std::size_t> active;  // by rate, slowest first: the order water-filling saturates them in
  for (std::size_t i = 0; i < m; ++i) {
    left_bits[i] = bytes[i] > 0.0 ? 8.0 * bytes[i] : 0.0;
    end_s[i] = latency_s;
    if (left_bits[i] > 0.0) active.push_back(i);
  }
  std::sort(active.begin(), active.end(), [&](std::size_t a, std::size_t b) {
    return rate_bps[a] < rate_bps[b] || (rate_bps[a] == rate_bps[b] && a < b);
  });
  std::vector<double> x_bps(m, 0.0);
  double now_s = latency_s;
  while (!active.empty()) {
    double capacity_bps = receiver_bps;
    std::size_t unsaturated = active.size();
    for (std::size_t i : active) {
      const double share_bps = capacity_bps / static_cast<double>(unsaturated);
      x_bps[i] = std::min(rate_bps[i], share_bps);
      capacity_bps -= x_bps[i];
      --unsaturated;
    }
    double phase_s = std::numeric_limits<double>::infinity();
    for (std::size_t i : active) phase_s = std::min(phase_s, left_bits[i] / x_bps[i]);
    now_s += phase_s;
    // Flows whose remaining bits end with the phase (to rounding) end together.
    std::vector<std::size_t> still;
    for (std::size_t i : active) {
      const double phase_i_s = left_bits[i] / x_bps[i];
      if (phase_i_s <= phase_s * (1.0 + 1e-12)) {
        left_bits[i] = 0.0;
        end_s[i] = now_s;
      } else {
        left_bits[i] -= x_bps[i] * phase_s;
        still.push_back(i);
      }
    }
    active.swap(still);
  }
}

}  // namespace uavsim
