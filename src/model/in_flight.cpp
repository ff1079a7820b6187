// Collection in flight: the step rule of in_flight.hpp, walked once for the model (the simulation sets
// SimGrid's bandwidths with the same steps, for_each_in_flight_step).

#include "uavsim/model/in_flight.hpp"

namespace uavsim {

InFlightUpload in_flight_upload(const Channel& channel, const InFlightSettings& settings, double distance_m,
                                double speed_mps, double bytes, double latency_s) {
  InFlightUpload upload;
  upload.lead_s = distance_m / speed_mps - in_flight_start_s(settings, distance_m, speed_mps);
  double left_bits = bytes > 0.0 ? 8.0 * bytes : 0.0;
  bool ended = false;
  double end_s = 0.0;  // from the upload's start
  if (left_bits == 0.0 && latency_s <= upload.lead_s) {
    ended = true;  // nothing to send: the latency alone, over before the arrival
    end_s = latency_s;
  }
  for_each_in_flight_step(channel, settings, distance_m, speed_mps, [&](double begin_s, double step_end_s, double rate_bps) {
    const double from_s = std::max(begin_s, latency_s);  // no bit flows before the latency is over
    if (ended || !(from_s < step_end_s)) return;
    const double capacity_bits = rate_bps * (step_end_s - from_s);
    if (capacity_bits >= left_bits) {
      ended = true;
      end_s = from_s + left_bits / rate_bps;
      left_bits = 0.0;
    } else {
      left_bits -= capacity_bits;
    }
  });
  upload.in_flight_bytes = (bytes > 0.0 ? bytes : 0.0) - left_bits / 8.0;
  if (ended) {
    upload.hover_s = 0.0;
    upload.end_s = end_s - upload.lead_s;
  } else {
    upload.hover_s = std::max(0.0, latency_s - upload.lead_s) + left_bits / channel.rate_below_bps();
    upload.end_s = upload.hover_s;
  }
  return upload;
}

}  // namespace uavsim
