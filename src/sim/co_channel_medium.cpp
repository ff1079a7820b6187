#include "uavsim/sim/co_channel_medium.hpp"

#include <simgrid/s4u/Link.hpp>

#include <algorithm>

namespace uavsim {

void CoChannelMedium::start(int node, int channel_index) {
  active_.push_back({node, nodes_m_.at(node), channel_index});
  apply();
}

void CoChannelMedium::end(int node) {
  std::erase_if(active_, [node](const ActiveUpload& u) { return u.node == node; });
  apply();
}

void CoChannelMedium::apply() {
  const std::vector<double> rates_bps = interfered_rates_bps(channel_, active_);
  for (std::size_t k = 0; k < active_.size(); ++k) links_.at(active_[k].node)->set_bandwidth(rates_bps[k] / 8.0);
}

}  // namespace uavsim
