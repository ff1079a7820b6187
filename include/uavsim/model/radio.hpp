#pragma once
// The time of one upload over a node's uplink: SimGrid's CM02 network model (without crosstraffic and
// without the TCP window bound, uavsim's defaults) gives a lone transfer exactly
//
//   t = latency + 8 bytes / rate
//
// over a route whose narrowest link has `rate` (bit/s) and whose links add up to `latency`. This is the
// one place that formula is written: the decision problem's service model (NodeService), the platform's
// routes and the tests all use it.

#include <limits>

namespace uavsim {

/// Seconds to upload `bytes` over a link of `rate_bps` bits per second and `latency_s` seconds.
inline double upload_time_s(double bytes, double rate_bps, double latency_s) {
  return (bytes > 0.0 ? bytes * 8.0 / rate_bps : 0.0) + latency_s;
}

/// A node's route to the UAV as an upload sees it: its latency and its narrowest link's rate.
struct Uplink {
  double latency_s = 0.0;  ///< the route's links, added up
  double rate_bps = std::numeric_limits<double>::infinity();  ///< the narrowest link's, bit/s
};

}  // namespace uavsim
