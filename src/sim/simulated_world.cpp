#include "uavsim/sim/simulated_world.hpp"

#include <simgrid/s4u.hpp>

XBT_LOG_EXTERNAL_CATEGORY(uavsim);
XBT_LOG_NEW_DEFAULT_SUBCATEGORY(uavsim_uav, uavsim, "the UAV's flights and uploads");

namespace sg4 = simgrid::s4u;

namespace uavsim {

void SimulatedWorld::reset() {
  for (SensorNode* node : nodes_) node->reset();
}

double SimulatedWorld::now_s() const { return sg4::Engine::get_clock(); }

Visit SimulatedWorld::visit(int from_location, int node) {
  Visit v;
  v.distance_m = problem_.leg(from_location, node).distance_m;
  const double depart_s = sg4::Engine::get_clock();
  sg4::this_actor::sleep_for(v.distance_m / problem_.speed_mps());
  const double arrive_s = sg4::Engine::get_clock();

  SensorNode& sensor = *nodes_[node];
  sensor.poll();
  const auto* report = sensor.uplink()->get<UploadReport>();
  const double end_s = sg4::Engine::get_clock();

  v.flight_s = arrive_s - depart_s;
  v.hover_s = end_s - arrive_s;
  v.energy_j = problem_.flight_power_w() * v.flight_s + problem_.hover_power_w() * v.hover_s;
  v.reported_residual_j = report->residual_j;
  v.uploaded_bytes = report->bytes;
  XBT_VERB("node-%d: flew %.3f m in %.6f s, hovered %.6f s, node battery %.3f J", node + 1, v.distance_m, v.flight_s,
           v.hover_s, report->residual_j);
  return v;
}

}  // namespace uavsim
