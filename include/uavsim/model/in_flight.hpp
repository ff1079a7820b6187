#pragma once
// Collection in flight (uavsim's extension, [radio] in_flight_range_m > 0; the fly-hover-communicate
// trade-off of Zeng, Xu and Zhang, "Energy minimization for wireless communication with rotary-wing UAV",
// IEEE TWC 2019). The UAV flies straight from a location to node a, d metres away (horizontally), at speed
// V; its horizontal distance to a at time tau of the flight is r(tau) = d - V tau. The node's upload starts
// when the UAV comes within range R of it:
//
//   tau_0 = max(0, (d - R) / V)                    the upload's start (0: the UAV sets off in range)
//   tau_a = d / V                                  the arrival over the node
//
// and carries the node's whole bytes D at tau_0. In flight the rate is held over steps of Delta
// (rate_step_s) from the upload's start, step j being [tau_0 + j Delta, min(tau_0 + (j + 1) Delta, tau_a)),
// each at the channel's rate at the UAV's position at the step's middle, rate(r(middle)). After the route's
// latency L (from the upload's start, as SimGrid's CM02 model delivers), the bits flow at those rates; what
// is left at the arrival is uploaded while hovering, at the rate right above the node, rate(0):
//
//   hover = max(0, tau_0 + L - tau_a) + 8 D_left / rate(0)      (0 if the upload ended in flight)
//
// The UAV's energy is P(V) over the flight and P(0) over the hover, as for any leg: collecting in flight
// shortens the hover, not the flight.

#include <algorithm>

#include "uavsim/model/channel.hpp"

namespace uavsim {

/// Collection in flight: the range at which the upload starts and the rate's step.
struct InFlightSettings {
  double range_m = 0.0;      ///< R, horizontal; 0: no collection in flight (the upload starts on arrival)
  double rate_step_s = 0.5;  ///< Delta
  bool enabled() const { return range_m > 0.0; }  ///< whether the upload starts in flight
};

/// One upload collected partly or wholly in flight.
struct InFlightUpload {
  double lead_s = 0.0;           ///< tau_a - tau_0: from the upload's start to the arrival
  double in_flight_bytes = 0.0;  ///< carried before the arrival
  double hover_s = 0.0;          ///< from the arrival to the upload's end (0: it ended in flight)
  double end_s = 0.0;            ///< the upload's end from the arrival: hover_s, or <= 0 if it ended in flight
};

/// tau_0: when, from the departure, the upload of a node `distance_m` away starts.
inline double in_flight_start_s(const InFlightSettings& settings, double distance_m, double speed_mps) {
  return distance_m > settings.range_m ? (distance_m - settings.range_m) / speed_mps : 0.0;
}

/// The upload of `bytes` to a UAV flying `distance_m` to the node at `speed_mps`, over `channel` with
/// `latency_s`, collected in flight as `settings` say.
InFlightUpload in_flight_upload(const Channel& channel, const InFlightSettings& settings, double distance_m,
                                double speed_mps, double bytes, double latency_s);

/// Calls `f(start_s, end_s, rate_bps)` for each step of the in-flight schedule of a flight of `distance_m`
/// at `speed_mps` (times from the upload's start, up to the arrival): the one step rule that the model
/// and the simulation both follow.
template <class F>
void for_each_in_flight_step(const Channel& channel, const InFlightSettings& settings, double distance_m,
                             double speed_mps, F&& f) {
  const double start_tau_s = in_flight_start_s(settings, distance_m, speed_mps);
  const double lead_s = distance_m / speed_mps - start_tau_s;
  for (long step = 0;; ++step) {
    const double begin_s = static_cast<double>(step) * settings.rate_step_s;
    if (!(begin_s < lead_s)) break;
    const double end_s = std::min(begin_s + settings.rate_step_s, lead_s);
    const double middle_tau_s = start_tau_s + 0.5 * (begin_s + end_s);
    f(begin_s, end_s, channel.rate_bps(std::max(0.0, distance_m - speed_mps * middle_tau_s)));
  }
}

}  // namespace uavsim
