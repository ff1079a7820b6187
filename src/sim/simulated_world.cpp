#include "uavsim/sim/simulated_world.hpp"

#include <simgrid/Exception.hpp>
#include <simgrid/s4u.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

XBT_LOG_EXTERNAL_CATEGORY(uavsim);
XBT_LOG_NEW_DEFAULT_SUBCATEGORY(uavsim_uav, uavsim, "the UAV's flights and uploads");

namespace sg4 = simgrid::s4u;

namespace uavsim {

void SimulatedWorld::reset() {
  if (faults_ != nullptr) faults_->end_episode();
  for (SensorNode* node : nodes_) node->reset();
  battery_.swap();
  if (faults_ != nullptr) faults_->begin_episode();
}

Visit SimulatedWorld::fly_home(int location) {
  Visit v;
  v.distance_m = problem_.home_leg(location).distance_m;
  const double depart_s = sg4::Engine::get_clock();
  sg4::this_actor::sleep_for(v.distance_m / problem_.speed_mps());
  v.flight_s = sg4::Engine::get_clock() - depart_s;
  v.energy_j = problem_.energy_j(v.flight_s, 0.0);
  battery_.spend(v.energy_j);
  return v;
}

void SimulatedWorld::wait_s(double duration_s) { sg4::this_actor::sleep_for(duration_s); }

NodeReading SimulatedWorld::read_node(int node) { return nodes_[node]->read(sg4::Engine::get_clock()); }

double SimulatedWorld::now_s() const { return sg4::Engine::get_clock(); }

Visit SimulatedWorld::visit(const State& state, int node) {
  Visit v;
  int from_location = state.location;
  if (problem_.needs_swap_before(state, node, battery_)) {
    // The step could strand the UAV: home first (the previous step kept enough for it), a fresh battery.
    const Visit home = fly_home(from_location);
    const double landed_s = sg4::Engine::get_clock();
    sg4::this_actor::sleep_for(problem_.uav_battery().swap_time_s);
    battery_.swap();
    v.distance_m = home.distance_m;
    v.flight_s = home.flight_s;
    v.ground_s = sg4::Engine::get_clock() - landed_s;
    v.battery_swaps = 1;
    from_location = 0;
  }
  const double leg_distance_m = problem_.distance_m(from_location, node);
  v.distance_m += leg_distance_m;
  const double leg_depart_s = sg4::Engine::get_clock();
  sg4::this_actor::sleep_for(leg_distance_m / problem_.speed_mps());
  const double arrive_s = sg4::Engine::get_clock();
  const double leg_flight_s = arrive_s - leg_depart_s;

  SensorNode& sensor = *nodes_[node];
  const std::uint64_t visit = ++visits_;
  sensor.request_upload(visit);
  try {
    const double timeout_s = problem_.hover_timeout_s();
    const auto* report = std::isinf(timeout_s) ? sensor.uplink()->get<UploadReport>()
                                               : sensor.uplink()->get<UploadReport>(timeout_s);
    if (report->visit != visit) {
      throw std::logic_error("node-" + std::to_string(node + 1) + " answered visit " + std::to_string(report->visit) +
                             " during visit " + std::to_string(visit));
    }
    v.reported_residual_j = report->residual_j;
    v.uploaded_bytes = report->bytes;
  } catch (const simgrid::TimeoutException&) {
    v.failure = ServiceFailure::timeout;
  } catch (const simgrid::NetworkFailureException&) {
    v.failure = sensor.powered() ? ServiceFailure::link_down : ServiceFailure::node_off;
  }
  // The UAV cannot tell a dead node from a silent one; the record says which it was.
  if (v.failure != ServiceFailure::none && !sensor.alive(sg4::Engine::get_clock())) v.failure = ServiceFailure::node_dead;
  sensor.withdraw_request();
  const double end_s = sg4::Engine::get_clock();

  v.flight_s += leg_flight_s;
  v.hover_s = end_s - arrive_s;
  v.energy_j = problem_.energy_j(v.flight_s, v.hover_s);
  battery_.spend(problem_.energy_j(leg_flight_s, v.hover_s));  // the detour home drew on the old battery
  if (v.failure == ServiceFailure::none) {
    XBT_VERB("node-%d: flew %.3f m in %.6f s, hovered %.6f s, node battery %.3f J", node + 1, v.distance_m, v.flight_s,
             v.hover_s, v.reported_residual_j);
  } else {
    XBT_VERB("node-%d: flew %.3f m in %.6f s, gave up after %.6f s of hovering: %s", node + 1, v.distance_m, v.flight_s,
             v.hover_s, failure_name(v.failure));
  }
  return v;
}

}  // namespace uavsim
