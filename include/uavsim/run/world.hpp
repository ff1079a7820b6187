#pragma once
// Where a policy's decisions are carried out. The simulation (SimGrid actors: flights, uploads, node
// batteries) and the offline model (the decision problem's analytic legs) both implement it, so that the
// episode loop, the learners and the outputs are one code for both.

#include <cmath>
#include <limits>

#include "uavsim/model/faults.hpp"

namespace uavsim {

/// What carrying out one decision measured.
struct Visit {
  double distance_m = 0.0;  ///< flown
  double flight_s = 0.0;    ///< from departure to arrival over the node
  double hover_s = 0.0;     ///< from arrival to the end of the node's upload, or until the UAV gave up
  double energy_j = 0.0;    ///< the UAV's energy over flight and hover
  double reported_residual_j = std::numeric_limits<double>::quiet_NaN();  ///< the node's report (NaN: none)
  double uploaded_bytes = 0.0;  ///< data the node uploaded in the hover (the model world carries none)
  ServiceFailure failure = ServiceFailure::none;  ///< why the upload failed; none: the node was served
};

/// Where decisions are carried out and measured: the simulation or the analytic model.
class World {
 public:
  virtual ~World() = default;
  /// Puts the world back in the scenario's initial state: the UAV at its start, nodes refilled.
  virtual void reset() = 0;
  /// The world's clock, in seconds.
  virtual double now_s() const = 0;
  /// Flies from `from_location` (0: start, i + 1: node i) to node `node`, hovers while it uploads (at most
  /// the problem's hover_timeout_s; a visit whose upload fails says why in Visit::failure).
  virtual Visit visit(int from_location, int node) = 0;
};

}  // namespace uavsim
