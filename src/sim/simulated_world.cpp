#include "uavsim/sim/simulated_world.hpp"

#include <simgrid/Exception.hpp>
#include <simgrid/s4u.hpp>

#include <cmath>
#include <limits>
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
  if (problem_.collects_in_flight()) {
    const double home_flight_s = v.flight_s;  // the detour home for a swap, if any (drawn on the old battery)
    fly_collecting(node, leg_distance_m, v);
    battery_.spend(problem_.energy_j(v.flight_s - home_flight_s, v.hover_s));
    return v;
  }
  sg4::this_actor::sleep_for(problem_.flight_s(from_location, node));
  const double arrive_s = sg4::Engine::get_clock();
  const double leg_flight_s = arrive_s - leg_depart_s;

  if (problem_.shares_medium()) {
    // The uploads in range: the decision problem's rule over the candidates still free at the arrival.
    problem_.range_candidates(state, node, candidates_);
    if (range_available_) {
      std::erase_if(candidates_, [this](int j) { return !range_available_(j); });
    }
    const double arrive_in_episode_s = state.time_s + (arrive_s - leg_depart_s) + v.flight_s + v.ground_s;
    problem_.shared_hover(state, node, arrive_in_episode_s, candidates_, v.range);
    if (range_claim_) {
      for (const RangeCollection& c : v.range) range_claim_(c.node);
    }
    radio_links_.at(node)->set_bandwidth(problem_.node(node).service.rate_bps / 8.0);  // right below
    if (!v.range.empty()) {
      hover_sharing(node, arrive_s, v);
      const double end_s = sg4::Engine::get_clock();
      v.flight_s += leg_flight_s;
      v.hover_s = end_s - arrive_s;
      v.energy_j = problem_.energy_j(v.flight_s, v.hover_s);
      battery_.spend(problem_.energy_j(leg_flight_s, v.hover_s));
      XBT_VERB("node-%d: flew %.3f m in %.6f s, hovered %.6f s with %zu uploads in range", node + 1, v.distance_m,
               v.flight_s, v.hover_s, v.range.size());
      return v;
    }
  }

  SensorNode& sensor = *nodes_[node];
  const std::uint64_t visit = ++*visit_counter_;
  UploadLinkPlan link;
  if (problem_.config().channel.random()) {
    link = {radio_links_.at(node), &draws_, draws_.draw(upload_, 0.0), upload_};
    ++upload_;
    v.upload_los = link.channel.los;
  }
  if (co_channel_ != nullptr) {
    link.changed_by_others = radio_links_.at(node);  // the medium resets its rate as others start and end
    co_channel_->start(node, channel_index_);
  }
  sensor.request_upload(visit, link);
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
  if (co_channel_ != nullptr) co_channel_->end(node);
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

void SimulatedWorld::fly_collecting(int node, double distance_m, Visit& v) {
  // Flight to the upload's start, then the steps of model/in_flight.hpp: the UAV, which knows where it is,
  // sets the node's link to each step's rate as it flies, and to the rate right above the node on arrival.
  const InFlightSettings& settings = problem_.config().in_flight;
  const Channel& channel = problem_.config().channel;
  const double depart_s = sg4::Engine::get_clock();
  sg4::this_actor::sleep_for(in_flight_start_s(settings, distance_m, problem_.speed_mps()));
  const double upload_start_s = sg4::Engine::get_clock();
  SensorNode& sensor = *nodes_[node];
  sg4::Link* link = radio_links_.at(node);
  const std::uint64_t visit = ++*visit_counter_;
  UploadLinkPlan rates;
  rates.changed_by_others = link;  // by the UAV, step by step as it closes in
  sensor.request_upload(visit, rates);
  UploadReport* report = nullptr;
  const sg4::CommPtr comm = sensor.uplink()->get_async<UploadReport>(&report);
  for_each_in_flight_step(channel, settings, distance_m, problem_.speed_mps(), [&](double, double end_s, double rate_bps) {
    link->set_bandwidth(rate_bps / 8.0);
    sg4::this_actor::sleep_until(upload_start_s + end_s);
  });
  const double arrive_s = sg4::Engine::get_clock();
  v.flight_s += arrive_s - depart_s;
  v.upload_lead_s = arrive_s - upload_start_s;
  auto failed = [&] { return sensor.powered() ? ServiceFailure::link_down : ServiceFailure::node_off; };
  bool done = false;
  try {
    done = comm->test();
    if (done) {
      v.in_flight_bytes = report->bytes;
      v.in_flight_end_s = comm->get_finish_time() - arrive_s;
    } else {
      v.in_flight_bytes = sensor.read(arrive_s).in_flight_bytes - comm->get_remaining();
      link->set_bandwidth(channel.rate_below_bps() / 8.0);
      const double timeout_s = problem_.hover_timeout_s();
      const std::vector<sg4::CommPtr> comms{comm};
      if (sg4::Comm::wait_any_for(comms, std::isinf(timeout_s) ? -1.0 : timeout_s) < 0) {
        comm->cancel();
        v.failure = ServiceFailure::timeout;
      }
    }
  } catch (const simgrid::Exception&) {
    v.failure = failed();
  }
  if (v.failure != ServiceFailure::none && !sensor.alive(sg4::Engine::get_clock())) v.failure = ServiceFailure::node_dead;
  sensor.withdraw_request();
  if (v.failure == ServiceFailure::none) {
    if (report->visit != visit) {
      throw std::logic_error("node-" + std::to_string(node + 1) + " answered visit " + std::to_string(report->visit) +
                             " during visit " + std::to_string(visit));
    }
    v.reported_residual_j = report->residual_j;
    v.uploaded_bytes = report->bytes;
  } else {
    v.in_flight_bytes = 0.0;
    v.in_flight_end_s = std::numeric_limits<double>::quiet_NaN();
  }
  v.hover_s = sg4::Engine::get_clock() - arrive_s;
  v.energy_j = problem_.energy_j(v.flight_s, v.hover_s);
}

void SimulatedWorld::hover_sharing(int node, double arrive_s, Visit& v) {
  // Flow 0 is the node below, flow k the k-th upload in range: each node's link at its rate from here, all
  // through the receiver, and SimGrid shares it.
  const std::size_t m = v.range.size() + 1;
  std::vector<int> flow_node(m);
  flow_node[0] = node;
  for (std::size_t k = 1; k < m; ++k) {
    flow_node[k] = v.range[k - 1].node;
    double rate_bps = 0.0;
    for (const RangeNeighbour& n : problem_.in_range(node)) {
      if (n.node == flow_node[k]) rate_bps = n.rate_bps;
    }
    radio_links_.at(flow_node[k])->set_bandwidth(rate_bps / 8.0);
  }
  std::vector<std::uint64_t> visit(m);
  std::vector<UploadReport*> report(m, nullptr);
  std::vector<sg4::CommPtr> comm(m);
  for (std::size_t k = 0; k < m; ++k) {
    visit[k] = ++*visit_counter_;
    nodes_[flow_node[k]]->request_upload(visit[k]);
    comm[k] = nodes_[flow_node[k]]->uplink()->get_async<UploadReport>(&report[k]);
  }
  std::vector<ServiceFailure> failure(m, ServiceFailure::none);
  std::vector<double> end_s(m, 0.0);
  std::vector<std::size_t> pending(m);
  for (std::size_t k = 0; k < m; ++k) pending[k] = k;
  const double deadline_s = arrive_s + problem_.hover_timeout_s();
  auto failed_now = [&](std::size_t k, ServiceFailure why) {
    failure[k] = why;
    end_s[k] = sg4::Engine::get_clock() - arrive_s;
  };
  while (!pending.empty()) {
    const double left_s = deadline_s - sg4::Engine::get_clock();
    if (!(left_s > 0.0)) break;
    std::vector<sg4::CommPtr> waiting;
    for (std::size_t k : pending) waiting.push_back(comm[k]);
    try {
      const ssize_t done = sg4::Comm::wait_any_for(waiting, std::isinf(left_s) ? -1.0 : left_s);
      if (done < 0) break;  // the hover timeout
      const std::size_t k = pending[static_cast<std::size_t>(done)];
      end_s[k] = sg4::Engine::get_clock() - arrive_s;
      pending.erase(pending.begin() + done);
    } catch (const simgrid::Exception&) {
      // One of them failed (its link or host went off, its node died): find which by testing each.
      std::vector<std::size_t> still;
      for (std::size_t k : pending) {
        try {
          if (comm[k]->test()) {
            end_s[k] = sg4::Engine::get_clock() - arrive_s;
          } else {
            still.push_back(k);
          }
        } catch (const simgrid::Exception&) {
          const SensorNode& sensor = *nodes_[flow_node[k]];
          failed_now(k, sensor.powered() ? ServiceFailure::link_down : ServiceFailure::node_off);
        }
      }
      pending.swap(still);
    }
  }
  for (std::size_t k : pending) {
    comm[k]->cancel();
    failed_now(k, ServiceFailure::timeout);
  }
  for (std::size_t k = 0; k < m; ++k) {
    SensorNode& sensor = *nodes_[flow_node[k]];
    if (failure[k] != ServiceFailure::none && !sensor.alive(sg4::Engine::get_clock())) failure[k] = ServiceFailure::node_dead;
    sensor.withdraw_request();
    if (failure[k] == ServiceFailure::none && report[k]->visit != visit[k]) {
      throw std::logic_error("node-" + std::to_string(flow_node[k] + 1) + " answered visit " +
                             std::to_string(report[k]->visit) + " during visit " + std::to_string(visit[k]));
    }
  }
  v.failure = failure[0];
  v.target_upload_s = end_s[0];
  if (failure[0] == ServiceFailure::none) {
    v.reported_residual_j = report[0]->residual_j;
    v.uploaded_bytes = report[0]->bytes;
  }
  for (std::size_t k = 1; k < m; ++k) {
    RangeCollection& c = v.range[k - 1];
    c.end_s = end_s[k];
    c.collected = failure[k] == ServiceFailure::none;
    c.uploaded_bytes = c.collected ? report[k]->bytes : 0.0;
    c.reported_residual_j = c.collected ? report[k]->residual_j : std::numeric_limits<double>::quiet_NaN();
  }
}

}  // namespace uavsim
