#pragma once
// The SimGrid platform of a scenario: host "uav", hosts "node-1" .. "node-n", and a route from each
// node to the UAV. Built in code from [radio] (a star zone "field" with one dedicated link "radio-i" per
// node) or read from an XML file, which must hold those hosts.

#include <simgrid/forward.h>

#include <string>
#include <vector>

#include "uavsim/model/radio.hpp"
#include "uavsim/scenario/scenario.hpp"

namespace uavsim {

/// The hosts of the field: the UAV's and the nodes'.
struct FieldHosts {
  simgrid::s4u::Host* uav = nullptr;  ///< host "uav"
  std::vector<simgrid::s4u::Host*> nodes;  ///< node-1 .. node-n
};

/// Builds the platform in code: zone "field", host "uav", host "node-i" and link "radio-i"
/// ([radio] rate_bps and latency_s) for every node of the scenario.
FieldHosts build_field_platform(const Scenario& scenario);

/// Loads `file` into `engine` and finds the hosts uav and node-1 .. node-`node_count`. Throws InputError
/// (naming the key `platform`) if the file cannot be read or parsed, or a host or a route is missing.
FieldHosts load_field_platform(simgrid::s4u::Engine& engine, const std::string& file, int node_count);

/// Node i's route to the UAV as an upload sees it: the latency of its links, added up, and the rate of the
/// narrowest (CM02 gives a lone transfer latency + bytes / bandwidth: model/radio.hpp).
std::vector<Uplink> route_uplinks(const FieldHosts& hosts);

}  // namespace uavsim
