#pragma once
// Where a policy's decisions are carried out. The simulation (SimGrid actors: flights, uploads, node
// batteries) and the offline model (the decision problem's analytic legs) both implement it, so that the
// episode loop, the learners and the outputs are one code for both.

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "uavsim/model/decision_problem.hpp"
#include "uavsim/model/faults.hpp"

namespace uavsim {

/// What carrying out one decision measured.
struct Visit {
  double distance_m = 0.0;  ///< flown
  double flight_s = 0.0;    ///< from departure to arrival over the node
  double hover_s = 0.0;     ///< from arrival to the end of the node's upload, or until the UAV gave up
  double ground_s = 0.0;    ///< landed at the base on the way, to swap the UAV's battery
  double energy_j = 0.0;    ///< the UAV's energy over flight and hover
  double reported_residual_j = std::numeric_limits<double>::quiet_NaN();  ///< the node's report (NaN: none)
  double uploaded_bytes = 0.0;  ///< data the node uploaded in the hover (the model world: what the service model predicts)
  ServiceFailure failure = ServiceFailure::none;  ///< why the upload failed; none: the node was served
  // The two small counts share the 4 bytes after `failure` (see the size check below).
  std::int16_t battery_swaps = 0;  ///< 1 if the UAV flew home first to swap its battery (the leg would have stranded it)
  std::int8_t upload_los = -1;  ///< the random channel (radio.los = random): 1 if the upload had line of sight, 0 if not; -1: the mean
  /// The shared medium (radio.range_m): the other nodes whose uploads the UAV took during the hover.
  std::vector<RangeCollection> range;
  double target_upload_s = 0.0;  ///< with `range`: from the arrival to the end of the node's own upload
  /// Collection in flight (radio.in_flight_range_m): how long before the arrival the node's upload started,
  /// what it carried before the arrival, and, if it ended in flight, when (from the arrival, <= 0).
  double upload_lead_s = 0.0;
  double in_flight_bytes = 0.0;  ///< see upload_lead_s
  double in_flight_end_s = std::numeric_limits<double>::quiet_NaN();  ///< see upload_lead_s (NaN: not in flight)

  /// Everything the step took: flight (with any detour home), time landed, hover.
  double elapsed_s() const { return flight_s + ground_s + hover_s; }
  /// From the arrival to the end of the node's own upload (or its failure): the hover, unless the UAV
  /// stayed for uploads in range after it.
  double target_end_s() const { return range.empty() ? hover_s : target_upload_s; }
};
// Every decision builds a Visit. GCC's generic tuning zeroes it with `rep stosq`, which costs markedly more
// from 16 quadwords on on the machines measured (docs/radio.md, "Speed", has the timings); the build asks GCC
// for vector stores instead (-mmemset-strategy, CMakeLists.txt), but a build without that flag (another
// compiler, other flags) still meets the cliff: keep it within 120 bytes.
static_assert(sizeof(void*) != 8 || sizeof(Visit) <= 120, "Visit grew past 15 quadwords: see the comment above");

/// What a node holds at some instant: the world's ground truth, for the metrics (the UAV knows only what
/// the nodes report). Its data is conserved: what it held at the start and generated since is what it
/// delivered, lost, still holds, or is uploading:
///
///   initial_bytes + initial_lost_bytes + generated_bytes = delivered_bytes + lost_bytes + buffered_bytes + in_flight_bytes
struct NodeReading {
  bool alive = true;  ///< its battery still holds energy
  double residual_j = std::numeric_limits<double>::quiet_NaN();  ///< battery (NaN: the world does not model it)
  double buffered_bytes = 0.0;   ///< data waiting for the UAV
  double lost_bytes = 0.0;       ///< data lost so far: buffer overflow, and the buffer of a dead node
  double generated_bytes = 0.0;  ///< data generated so far
  double initial_bytes = 0.0;    ///< held at the start (what fitted in its buffer)
  double initial_lost_bytes = 0.0;  ///< given at the start but beyond its buffer: lost at once (in lost_bytes)
  double delivered_bytes = 0.0;  ///< delivered to the UAV by uploads that completed
  double in_flight_bytes = 0.0;  ///< taken from the buffer by an upload under way
  double died_at_s = std::numeric_limits<double>::infinity();  ///< when its battery emptied (infinity: alive)
};

/// Where decisions are carried out and measured: the simulation or the analytic model.
class World {
 public:
  virtual ~World() = default;
  /// Puts the world back in the scenario's initial state: the UAV at its start with a full battery, nodes
  /// with their initial data and charge.
  virtual void reset() = 0;
  /// The world's clock, in seconds.
  virtual double now_s() const = 0;
  /// Flies from `state`'s location (0: start, i + 1: node i) to node `node`, hovers while it uploads (at
  /// most the problem's hover_timeout_s; a visit whose upload fails says why in Visit::failure).
  /// Before the flight it checks the UAV's battery (DecisionProblem::energy_to_serve_and_return_j): if the
  /// step could strand it, the UAV flies home, swaps its battery, and flies from the base instead.
  virtual Visit visit(const State& state, int node) = 0;
  /// Flies from `location` back to the base, without a visit (the end of a round).
  virtual Visit fly_home(int location) = 0;
  /// Stays landed at the base for `duration_s` (between rounds): time passes, the UAV spends nothing.
  virtual void wait_s(double duration_s) = 0;
  /// What node `node` holds now: ground truth for the metrics.
  virtual NodeReading read_node(int node) = 0;
  /// The random channel: the next upload gets the first draw again. Each policy's run starts here, so that
  /// policies run one after another meet the same channel draws, upload by upload (common random numbers).
  virtual void restart_channel_draws() {}
};

}  // namespace uavsim
