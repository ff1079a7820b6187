#include "uavsim/sim/co_channel_medium.hpp"

#include <simgrid/s4u/Link.hpp>

#include <algorithm>

namespace uavsim {

void CoChannelMedium::start(int node, int channel_index) {
  active_.push_back({node, nodes_m_.at(node), channel_index});
  ++version_;
  apply();
}

void CoChannelMedium::end(int node) {
  std::erase_if(active_, [node](const ActiveUpload& u) { return u.node == node; });
  ++version_;
  apply();
}

void CoChannelMedium::apply() {
  // Setting a bandwidth is a simcall: other UAVs' actors may run in between, and start or end uploads. So
  // the rates come from a copy of the uploads under way, and are set again if those changed meanwhile:
  // whichever actor sets last sets the rates of the uploads under way then (all at the same instant).
  for (;;) {
    const unsigned long version = version_;
    const std::vector<ActiveUpload> uploads = active_;
    const std::vector<double> rates_bps = interfered_rates_bps(channel_, uploads);
    for (std::size_t k = 0; k < uploads.size(); ++k) links_.at(uploads[k].node)->set_bandwidth(rates_bps[k] / 8.0);
    if (version == version_) return;
  }
}

}  // namespace uavsim
