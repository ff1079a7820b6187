#pragma once
// The time of one upload over a node's dedicated radio link: SimGrid's CM02 network model (without
// crosstraffic and without the TCP window bound, uavsim's defaults) gives a lone transfer exactly
// latency + size / bandwidth.

namespace uavsim {

/// Seconds to upload `bytes` over a link of `rate_bps` bits per second and `latency_s` seconds.
inline double upload_time_s(double bytes, double rate_bps, double latency_s) { return bytes * 8.0 / rate_bps + latency_s; }

}  // namespace uavsim
