#pragma once
// Injected faults: a plan of outages, each on one node and each an interval of episode time (seconds
// from the start of every episode, training and evaluation alike, so that every episode meets the same
// faults and a policy's numbers do not depend on which policies ran before it):
//
//   node_off   the node's host is turned off: its actor dies, an upload in progress fails at that
//              instant; at `until_s` the host is turned back on and the node answers again (its data,
//              not uploaded, is still there)
//   link_down  the node's radio link (every link of its route to the UAV) is down: an upload in
//              progress fails at that instant, one started while it is down fails at once
//   silent     the node does not answer the UAV (it is alive but never uploads); a node whose battery is
//              empty is a silent node
//
// The UAV hovers at most `hover_timeout_s` over a node for its upload. A visit whose upload fails or times
// out is a failed step of the decision problem (decision_problem.hpp: no reward, the time and energy
// count). upload() is the analytic prediction of one visit under the plan; the simulation reaches the same
// outcome through SimGrid (hosts and links turned off, a timed-out receive), and the tests hold the two
// equal. No SimGrid here.

#include <cstdint>
#include <limits>
#include <vector>

namespace uavsim {

/// How a node's upload ended, as the UAV saw it.
enum class ServiceFailure : std::uint8_t {
  none,       ///< the upload completed: the node is served
  timeout,    ///< no complete upload within hover_timeout_s (node silent, off, or too slow)
  node_off,   ///< the node's host went off during its upload
  link_down,  ///< the radio link was down when the upload started, or went down during it
  node_dead,  ///< the node's battery was empty when the UAV arrived, or emptied during the upload
};

/// "timeout", "node-off", "link-down"; "" for none. The name used in the outputs.
const char* failure_name(ServiceFailure failure);

/// The kinds of outage, each a key of the scenario's [faults] section.
enum class FaultKind : std::uint8_t {
  node_off,   ///< the node's host is turned off
  link_down,  ///< the node's radio link (its route to the UAV) is down
  silent,     ///< the node does not answer the UAV
};

/// "node_off", "link_down", "silent": the scenario key of the kind.
const char* fault_key(FaultKind kind);

/// One outage: `kind` on node `node` (0-based) over [from_s, until_s) of episode time.
struct Fault {
  FaultKind kind = FaultKind::silent;  ///< what fails
  int node = 0;                        ///< 0-based node it fails
  double from_s = 0.0;                 ///< start, seconds from the start of the episode
  double until_s = std::numeric_limits<double>::infinity();  ///< infinity: for the rest of the episode
};

/// What one visit's upload gives: the hover (from arrival to completion or giving up) and how it ended.
struct UploadOutcome {
  double hover_s = 0.0;                           ///< from arrival to completion, or until the UAV gave up
  ServiceFailure failure = ServiceFailure::none;  ///< none: completed
};

/// The outages of a scenario ([faults]), and the analytic outcome of a visit under them.
class FaultPlan {
 public:
  FaultPlan() = default;  ///< no faults
  /// The outages `faults`, in any order; overlaps nest.
  explicit FaultPlan(std::vector<Fault> faults) : faults_(std::move(faults)) {}

  bool empty() const { return faults_.empty(); }                   ///< no outage at all
  const std::vector<Fault>& faults() const { return faults_; }     ///< every outage, in the plan's order
  void add(const Fault& fault) { faults_.push_back(fault); }       ///< one more outage

  /// Whether an outage of `kind` covers node `node` at episode time `t_s`.
  bool covers(FaultKind kind, int node, double t_s) const;

  /// The analytic outcome of a visit to `node` arriving at episode time `arrive_s`, whose upload takes
  /// `service_s` when nothing fails, with the UAV giving up `timeout_s` after its arrival:
  ///  - the node starts uploading at the first instant from the arrival on at which its host is on and it
  ///    answers (a host turned back on, or a silence ending, while the UAV hovers: it starts then);
  ///  - if that instant is not before the deadline (arrival + timeout), the visit times out;
  ///  - if the link is down at that instant, the upload fails at once (link_down);
  ///  - otherwise the first of: the host turned off (node_off), the link going down (link_down), or the
  ///    deadline (timeout), strictly inside the upload, ends it; else it completes.
  UploadOutcome upload(int node, double arrive_s, double service_s, double timeout_s) const;

 private:
  std::vector<Fault> faults_;
};

}  // namespace uavsim
