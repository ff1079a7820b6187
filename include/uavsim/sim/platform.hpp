#pragma once
// The SimGrid platform of a scenario: host "uav", hosts "node-1" .. "node-n", and a route from each
// node to the UAV. Built in code from [radio] (a star zone "field" with one dedicated link "radio-i" per
// node) or read from an XML file, which must hold those hosts.

#include <simgrid/forward.h>

#include <string>
#include <vector>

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

/// The time of node i's upload of `data_bytes` over its route to the UAV: latency + bytes / bandwidth of
/// the narrowest link (what CM02 gives a lone transfer).
std::vector<double> route_service_times_s(const FieldHosts& hosts, double data_bytes);
/// The same with node i uploading `data_bytes[i]`.
std::vector<double> route_service_times_s(const FieldHosts& hosts, const std::vector<double>& data_bytes);

}  // namespace uavsim
