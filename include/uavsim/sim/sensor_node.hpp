#pragma once
// A sensor node as a SimGrid actor (a daemon on its host). It holds its data buffer (DataBuffer: sensing
// fills it at a constant rate, what overflows is lost) and its battery (NodeBattery); when the UAV arrives
// overhead and asks, it uploads the whole buffer to the UAV through SimGrid's network, and the upload
// carries a report of its residual energy. The battery drains at the idle power between uploads and at the
// transmit power during one, brought up to date at each change, so its death time is exact: a node whose
// battery empties dies at that instant (an upload in progress fails then: the put is bounded by it), never
// answers again, and its unsent data counts as lost.
//
// Faults (fault_injector.hpp) act through three switches: a node that does not answer (silent, or dead)
// ignores the UAV's requests; a node powered off loses its actor (SimGrid kills the actors of a host
// turned off, which fails an upload in progress) and draws no power, and powered on again it gets a new
// actor that answers a request still pending; its radio link can be turned off by the injector.
//
// The node uploads only while the UAV waits for that very visit: the request is withdrawn when the UAV
// gives up, so a late upload can never reach a later visit's receive (and each report carries its visit
// number, which the UAV checks).

#include <simgrid/forward.h>
#include <simgrid/s4u/Mailbox.hpp>
#include <simgrid/s4u/Semaphore.hpp>

#include <cstdint>

#include "uavsim/model/battery.hpp"
#include "uavsim/model/data_buffer.hpp"
#include "uavsim/model/random_channel.hpp"
#include "uavsim/run/world.hpp"

namespace uavsim {

/// What a node's upload carries besides its data.
struct UploadReport {
  int node = 0;               ///< 0-based index
  std::uint64_t visit = 0;    ///< the UAV's visit this upload answers
  double residual_j = 0.0;    ///< battery at the start of the upload
  double bytes = 0.0;         ///< data in the upload
};

/// How the node's link changes during one upload under the random channel (model/random_channel.hpp): the
/// node's transmitter sets its link's bandwidth to each block's rate, from the upload's start. Without a
/// link, the link keeps the bandwidth it has (the mean channel).
struct UploadLinkPlan {
  simgrid::s4u::Link* link = nullptr;  ///< the node's own link
  const ChannelDraws* draws = nullptr;  ///< the UAV's draws (not owned)
  UploadChannel channel;                ///< this upload's, drawn by the UAV when it asked
  std::uint64_t upload = 0;             ///< its number among the UAV's uploads
  /// The node's own link when others change its bandwidth during the upload (the UAV in flight, the
  /// co-channel medium); null when nothing does. Block fading is `link` with a fading channel.
  simgrid::s4u::Link* changed_by_others = nullptr;
};

/// The bandwidth a link has, for an instant, when a transfer whose rate may rise starts on it (over a route
/// without latency SimGrid 3.32 never lets a flow above its link's bandwidth at its start: SensorNode's
/// put_unbounded), bytes/s: 8e30 bit/s, far above any rate the channel gives, and far below overflow.
inline constexpr double kOpenLinkBytesPerS = 1e30;

/// A sensor node's actor: its buffer and battery, and an upload each time the UAV polls it.
class SensorNode {
 public:
  /// Node `index` (0-based) on `host`, with its battery and its data buffer.
  SensorNode(int index, simgrid::s4u::Host* host, const NodeEnergyParams& energy, const NodeDataParams& data);
  /// Node `index` on `host` holding `data_bytes` at the start and generating none (the paper's fixed data).
  SensorNode(int index, simgrid::s4u::Host* host, double data_bytes, const NodeEnergyParams& energy);

  /// Starts the node's actor on its host.
  void start();
  /// Back to the initial state (initial buffer and charge, answering) at the current simulated time.
  void reset();

  /// What the node holds at `now_s` (not before the last change): ground truth for the metrics, which the
  /// UAV does not see (it knows only what the nodes report).
  NodeReading read(double now_s);
  /// Whether the battery still holds energy at `now_s`.
  bool alive(double now_s) const { return battery_.alive(now_s); }

  /// The UAV is overhead and waits for visit `visit` (> 0): the node starts its upload now if it answers
  /// (no simulated time passes), or as soon as it answers again.
  void request_upload(std::uint64_t visit, const UploadLinkPlan& link = {}) {
    requested_visit_ = visit;
    requested_link_ = link;
    wake_->release();
  }
  /// The UAV gave up waiting: an upload not started yet must not start later.
  void withdraw_request() { requested_visit_ = 0; }
  /// Where the node's upload arrives; the payload is an UploadReport*.
  simgrid::s4u::Mailbox* uplink() const { return uplink_; }

  /// Whether the node answers the UAV's requests. A node that does not (silent, or its battery empty) is
  /// alive but never uploads; the UAV times out.
  bool answering() const { return answering_; }
  /// Makes the node answer (a request pending is then served at once) or stop answering.
  void set_answering(bool answering);

  /// Turns the node's host off: its actor dies, an upload in progress fails, the battery draws nothing.
  void power_off();
  /// Turns the node's host back on: a new actor, which answers a request still pending.
  void power_on();
  /// Whether the node's host is on.
  bool powered() const;

  int index() const { return index_; }  ///< 0-based
  simgrid::s4u::Host* host() const { return host_; }  ///< where its actor runs

 private:
  void run();
  void upload(std::uint64_t visit, const UploadLinkPlan& link);
  /// Sends `bytes` over the uplink, the link's bandwidth following `link`'s blocks; bounded by `death_s`.
  void send(std::uint64_t bytes, const UploadLinkPlan& link, double start_s, double death_s);
  /// Once the battery has emptied (before `now_s`): the buffer is lost at that instant, once.
  void settle(double now_s);

  int index_;
  simgrid::s4u::Host* host_;
  NodeEnergyParams energy_;
  NodeDataParams data_;
  NodeBattery battery_;
  DataBuffer buffer_;
  bool buried_ = false;  // settle() has written off a dead node's buffer
  bool answering_ = true;
  double in_flight_bytes_ = 0.0;   // taken from the buffer by the upload under way, not delivered yet
  double delivered_bytes_ = 0.0;   // delivered by completed uploads since the last reset
  std::uint64_t requested_visit_ = 0;  // 0: no request pending
  UploadLinkPlan requested_link_;      // the pending request's link
  simgrid::s4u::SemaphorePtr wake_;    // released on a request, and when the node answers again
  simgrid::s4u::Mailbox* uplink_;
  UploadReport report_;
};

}  // namespace uavsim
