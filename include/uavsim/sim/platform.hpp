#pragma once
// The SimGrid platform of a scenario: host "uav", hosts "node-1" .. "node-n", and a route from each
// node to the UAV. Built in code from [radio] (a star zone "field" with one dedicated link "radio-i" per
// node, at the channel's rate right above the node: rate_bps, or the a2g rate at the UAV's altitude) or
// read from an XML file, which must hold those hosts.
//
// A fleet (fleet.uavs = K > 1) has hosts "uav-1" .. "uav-K" instead, each reached from every node over the
// node's link. With the shared medium (radio.range_m > 0) each UAV's host also has a receiver link ("rx",
// or "rx-k" in a fleet) of the channel's rate right below it, on every route to it: concurrent uploads to
// one UAV share it, max-min fairly, as CM02 shares any link (model/shared_medium.hpp), while each is held to
// its own link's rate, which the UAV sets before each upload to the channel's rate from where it hovers.

#include <simgrid/forward.h>

#include <string>
#include <vector>

#include "uavsim/model/radio.hpp"
#include "uavsim/scenario/scenario.hpp"

namespace uavsim {

/// The hosts of the field: the UAV's and the nodes'.
struct FieldHosts {
  simgrid::s4u::Host* uav = nullptr;  ///< host "uav" (a fleet's first UAV, "uav-1")
  std::vector<simgrid::s4u::Host*> nodes;  ///< node-1 .. node-n
  std::vector<simgrid::s4u::Host*> uavs;   ///< every UAV's host: {uav} for one UAV
  std::vector<simgrid::s4u::Link*> radios;  ///< built in code: node i's link "radio-i"
};

/// Builds the platform in code: zone "field", host "uav" (or "uav-1" .. "uav-K"), host "node-i" and link
/// "radio-i" (the channel's rate right above the node, [radio] latency_s) for every node of the scenario,
/// and with the shared medium each UAV's receiver link.
FieldHosts build_field_platform(const Scenario& scenario);

/// Loads `file` into `engine` and finds the hosts uav and node-1 .. node-`node_count`. Throws InputError
/// (naming the key `platform`) if the file cannot be read or parsed, or a host or a route is missing.
FieldHosts load_field_platform(simgrid::s4u::Engine& engine, const std::string& file, int node_count);

/// Node i's route to the UAV as an upload sees it: the latency of its links, added up, and the rate of the
/// narrowest (CM02 gives a lone transfer latency + bytes / bandwidth: model/radio.hpp).
std::vector<Uplink> route_uplinks(const FieldHosts& hosts);

}  // namespace uavsim
