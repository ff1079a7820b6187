#pragma once
// Concurrent uploads to one UAV (the shared medium, [radio] range_m): while the UAV hovers, several nodes
// upload at once, flow i over its own uplink of rate r_i (the channel's rate from where the UAV hovers) and
// every flow through the UAV's receiver, of capacity C (the rate of a node right below it: the best the
// channel gives). The flows share the receiver max-min fairly, as SimGrid's CM02 model shares a link among
// the flows that cross it (no TCP window bound, no crosstraffic): at every instant, with A the flows still
// uploading,
//
//   x_i = min(r_i, s),   s such that sum_{i in A} x_i = C   (or x_i = r_i if sum_{i in A} r_i <= C)
//
// (water-filling), and each flow ends when its 8 b_i bits are through; when one ends, the others share
// again. All start together, after the route's latency. This is the one place the sharing is written down:
// the decision problem predicts a hover with it, and the tests hold SimGrid's measured ends to it.

#include <span>

namespace uavsim {

/// The ends of concurrent uploads that start together: flow i carries `bytes[i]` at most at `rate_bps[i]`,
/// all sharing `receiver_bps`, after `latency_s`. Writes into `end_s[i]` when flow i ends (from the start,
/// latency included; a flow of no data ends at the latency). The spans have one size.
void shared_upload_ends(std::span<const double> bytes, std::span<const double> rate_bps, double receiver_bps,
                        double latency_s, std::span<double> end_s);

}  // namespace uavsim
