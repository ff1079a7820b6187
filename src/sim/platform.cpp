#include "uavsim/sim/platform.hpp"

#include <simgrid/s4u.hpp>

#include <filesystem>
#include <limits>

#include "uavsim/common/errors.hpp"
#include "uavsim/model/random_channel.hpp"

namespace sg4 = simgrid::s4u;

namespace uavsim {

FieldHosts build_field_platform(const Scenario& scenario) {
  auto* zone = sg4::create_star_zone("field");
  FieldHosts hosts;
  // The random channel sets each upload's bandwidth as it goes (SimulatedWorld); the links start at the rate
  // whose time planners expect, which route_uplinks() reads back into the decision problem.
  const double rate_below_bps = expected_rate_bps(scenario_channel(scenario), 0.0);
  // Host speed is irrelevant (nothing computes), but SimGrid needs one.
  const int uavs = scenario.fleet.uavs;
  for (int k = 0; k < uavs; ++k) {
    std::string uav_name = "uav", rx_name = "rx";
    if (uavs > 1) {
      const std::string suffix = std::to_string(k + 1);
      uav_name.append("-").append(suffix);
      rx_name.append("-").append(suffix);
    }
    sg4::Host* uav = zone->create_host(uav_name, 1e9);
    if (scenario.radio.range_m > 0.0) {
      sg4::Link* receiver = zone->create_link(rx_name, rate_below_bps / 8.0)->seal();
      zone->add_route(uav->get_netpoint(), nullptr, nullptr, nullptr, {sg4::LinkInRoute(receiver)}, true);
    }
    hosts.uavs.push_back(uav);
  }
  hosts.uav = hosts.uavs.front();
  for (std::size_t i = 0; i < scenario.nodes.size(); ++i) {
    const std::string id = std::to_string(i + 1);
    sg4::Host* host = zone->create_host("node-" + id, 1e9);
    sg4::Link* radio = zone->create_link("radio-" + id, rate_below_bps / 8.0)  // SimGrid: bytes/s
                           ->set_latency(scenario.radio.latency_s)
                           ->seal();
    zone->add_route(host->get_netpoint(), nullptr, nullptr, nullptr, {sg4::LinkInRoute(radio)}, true);
    hosts.nodes.push_back(host);
    hosts.radios.push_back(radio);
  }
  zone->seal();
  return hosts;
}

FieldHosts load_field_platform(sg4::Engine& engine, const std::string& file, int node_count) {
  if (!std::filesystem::is_regular_file(file)) {
    throw SettingError("platform", file, "no such platform file");
  }
  try {
    engine.load_platform(file);
  } catch (const std::exception& e) {
    throw SettingError("platform", file, std::string("cannot load: ") + e.what());
  }
  FieldHosts hosts;
  auto find = [&](const std::string& name) {
    sg4::Host* host = engine.host_by_name_or_null(name);
    if (host == nullptr) throw SettingError("platform", file, "it has no host '" + name + "'");
    return host;
  };
  hosts.uav = find("uav");
  hosts.uavs = {hosts.uav};
  for (int i = 1; i <= node_count; ++i) hosts.nodes.push_back(find("node-" + std::to_string(i)));
  return hosts;
}

std::vector<Uplink> route_uplinks(const FieldHosts& hosts) {
  std::vector<Uplink> uplinks;
  for (const sg4::Host* node : hosts.nodes) {
    std::vector<sg4::Link*> links;
    Uplink uplink;
    node->route_to(hosts.uav, links, &uplink.latency_s);
    double bandwidth_bytes_per_s = std::numeric_limits<double>::infinity();
    for (const sg4::Link* link : links) bandwidth_bytes_per_s = std::min(bandwidth_bytes_per_s, link->get_bandwidth());
    uplink.rate_bps = bandwidth_bytes_per_s * 8.0;  // SimGrid's bandwidths are in bytes/s
    uplinks.push_back(uplink);
  }
  return uplinks;
}

}  // namespace uavsim
