#pragma once
// The fleet's shared radio channels ([radio] channels >= 1): which uploads are under way on which channel,
// and each one's SINR rate (model/interference.hpp), set on its node's link whenever an upload starts or
// ends. SimGrid carries each flow across the changes. Call start() and end() from the UAVs' actors.

#include <simgrid/forward.h>

#include <vector>

#include "uavsim/model/interference.hpp"

namespace uavsim {

/// The uploads under way on the fleet's channels, and their links' bandwidths.
class CoChannelMedium {
 public:
  /// Node i uploads over `links[i]` from `nodes_m[i]`; rates from `channel` (a2g).
  CoChannelMedium(const Channel& channel, std::vector<simgrid::s4u::Link*> links, std::vector<Position> nodes_m)
      : channel_(channel), links_(std::move(links)), nodes_m_(std::move(nodes_m)) {}

  /// Node `node`'s upload to a UAV on `channel_index` starts now: every upload's rate is recomputed.
  void start(int node, int channel_index);
  /// Node `node`'s upload ended (or the UAV gave up on it): the others' rates are recomputed.
  void end(int node);
  /// Sets every upload's rate again: a node calls it once its transfer started on its opened link
  /// (SensorNode::send), so that a rate that rises later (an interferer ended) is not capped by SimGrid.
  void apply();

 private:

  Channel channel_;
  std::vector<simgrid::s4u::Link*> links_;
  std::vector<Position> nodes_m_;
  std::vector<ActiveUpload> active_;
  unsigned long version_ = 0;  // counts the changes of active_, which apply() checks
};

}  // namespace uavsim
