#pragma once
// A sensor node as a SimGrid actor (a daemon on its host). It holds its buffered data and its battery;
// when the UAV arrives overhead it uploads the buffer to the UAV through SimGrid's network, and the
// upload carries a report of its residual energy. The battery drains at the idle power between uploads
// and at the transmit power during one, brought up to date at each change (NodeBattery).

#include <simgrid/s4u/Mailbox.hpp>
#include <simgrid/s4u/Semaphore.hpp>

#include "uavsim/model/battery.hpp"

namespace uavsim {

/// What a node's upload carries besides its data.
struct UploadReport {
  int node = 0;             ///< 0-based index
  double residual_j = 0.0;  ///< battery at the start of the upload
  double bytes = 0.0;       ///< data in the upload
};

/// A sensor node's actor: its buffer and battery, and an upload each time the UAV polls it.
class SensorNode {
 public:
  /// Node `index` (0-based) on `host`; it uploads `data_bytes` per visit.
  SensorNode(int index, simgrid::s4u::Host* host, double data_bytes, const NodeEnergyParams& energy);

  /// Starts the node's actor on its host.
  void start();
  /// Back to the initial state (full buffer, full battery) at the current simulated time.
  void reset();
  /// The UAV is overhead: the node starts its upload now (no simulated time passes).
  void poll() { poll_->release(); }
  /// Where the node's upload arrives; the payload is an UploadReport*.
  simgrid::s4u::Mailbox* uplink() const { return uplink_; }

  int index() const { return index_; }  ///< 0-based
  simgrid::s4u::Host* host() const { return host_; }  ///< where its actor runs

 private:
  void run();

  int index_;
  simgrid::s4u::Host* host_;
  double data_bytes_;
  NodeEnergyParams energy_;
  NodeBattery battery_;
  double buffered_bytes_;
  simgrid::s4u::SemaphorePtr poll_;
  simgrid::s4u::Mailbox* uplink_;
  UploadReport report_;
};

}  // namespace uavsim
