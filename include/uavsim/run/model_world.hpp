#pragma once
// The decision problem as a world: every visit takes exactly the analytic leg. No SimGrid: this is the
// offline trainer's world and the reference the simulation is tested against. Given a fault plan, a visit
// meets the plan's faults as FaultPlan::upload() predicts them (times from the start of each episode).
// The UAV's battery is accounted as in the simulation: a step that could strand the UAV starts with a
// flight home and a battery swap. Nodes are not modelled beyond their service time (read_node() knows
// nothing of their batteries or buffers). With the shared medium, a visit also collects the nodes in range
// that the decision problem's shared hover takes. With the random channel ([radio] los, shadowing_db,
// fading), each upload draws its link as the simulation's does (model/random_channel.hpp): the n-th upload
// of this world gets the n-th draw. Its clock measures each flight, swap and hover as the simulation's
// measures them, (t + d) - t, so that the two worlds' records are equal to the bit (elapse_s below).

#include <cmath>
#include <cstdint>
#include <vector>

#include "uavsim/model/decision_problem.hpp"
#include "uavsim/model/faults.hpp"
#include "uavsim/model/random_channel.hpp"
#include "uavsim/model/uav_battery.hpp"
#include "uavsim/run/world.hpp"

namespace uavsim {

/// The analytic world: each visit is DecisionProblem::leg, measured on the world's clock.
class ModelWorld final : public World {
 public:
  /// The world of `problem`, its clock at 0. Given `faults` (not empty), visits meet them (not owned).
  explicit ModelWorld(const DecisionProblem& problem, const FaultPlan* faults = nullptr)
      : problem_(problem), faults_(faults != nullptr && !faults->empty() ? faults : nullptr),
        battery_(problem.uav_battery()), random_channel_(problem.config().channel.random()),
        draws_(problem.config().channel, 0), plain_(is_plain()) {}

  void reset() override {
    episode_start_s_ = clock_s_;
    battery_.swap();
  }
  double now_s() const override { return clock_s_; }
  /// The clock back to 0 (after reset(): the episode starts at 0), so that an episode's numbers repeat to
  /// the bit from episode to episode (the random channel's draws go on).
  void restart_clock() { clock_s_ = episode_start_s_ = 0.0; }

  Visit visit(const State& state, int node) override {
    // The plain visit (a lone upload at the node's rate, no faults) is the offline trainer's every step,
    // kept small enough to be inlined into the episode loop; the rest is out of line.
    return plain_ ? plain_visit(state, node) : channel_visit(state, node);
  }
  Visit fly_home(int location) override {
    const Leg home = problem_.home_leg(location);
    Visit v;
    v.distance_m = home.distance_m;
    v.flight_s = elapse_s(home.flight_s);
    v.energy_j = problem_.energy_j(v.flight_s, 0.0);
    battery_.spend(v.energy_j);
    return v;
  }

  void wait_s(double duration_s) override { elapse_s(duration_s); }
  void restart_channel_draws() override { upload_ = 0; }
  NodeReading read_node(int) override { return {}; }

  /// What is left in the UAV's battery.
  double battery_remaining_j() const { return battery_.remaining_j(); }
  /// Every upload at its expected time instead of drawing the random channel: the decision problem's own
  /// prediction (what planners expect).
  void use_expected_channel() {
    random_channel_ = false;
    plain_ = is_plain();
  }

 private:
  /// Where a visit's leg to its node started, and its flight time (what the battery spends besides the
  /// hover).
  struct LegFlight {
    int from_location;
    double flight_s;
  };

  /// The flight of a visit to `node`: home for a battery swap first when the step could strand the UAV,
  /// then the leg (from the base after a swap). Fills the visit's distance, flight, ground time and swaps.
  LegFlight fly_to(const State& state, int node, Visit& v) {
    int from_location = state.location;
    if (problem_.needs_swap_before(state, node, battery_)) {
      const Leg home = problem_.home_leg(from_location);
      v.distance_m = home.distance_m;
      v.flight_s = elapse_s(home.flight_s);
      v.ground_s = elapse_s(problem_.uav_battery().swap_time_s);
      v.battery_swaps = 1;
      battery_.swap();  // the flight home drew on the old battery, which the previous step kept enough for
      from_location = 0;
    }
    const double leg_distance_m = problem_.distance_m(from_location, node);
    const double leg_flight_s = elapse_s(problem_.flight_s(from_location, node));
    v.distance_m += leg_distance_m;
    v.flight_s += leg_flight_s;
    return {from_location, leg_flight_s};
  }

  /// The hover's energy and the battery's account, once the visit's flight and hover are measured.
  void spend(Visit& v, double leg_flight_s) {
    v.energy_j = problem_.energy_j(v.flight_s, v.hover_s);
    battery_.spend(problem_.energy_j(leg_flight_s, v.hover_s));
  }

  /// A visit without faults whose upload is one transfer at the link's rate, as SimGrid carries it: what
  /// the node holds when the UAV arrives (the decision problem's data at that instant).
  Visit plain_visit(const State& state, int node) {
    Visit v;
    const LegFlight leg = fly_to(state, node, v);
    const double latency_s = problem_.node(node).service.latency_s;
    if (problem_.fixed_uploads(state)) {  // the scenario's data, whenever the UAV arrives
      v.uploaded_bytes = problem_.fixed_upload_bytes(node);
      v.hover_s = elapse_upload_s(latency_s, problem_.fixed_transfer_s(node));
    } else {
      const double arrive_s = state.time_s + v.flight_s + v.ground_s;
      v.uploaded_bytes = problem_.upload_bytes_at(state, node, arrive_s);
      v.hover_s = elapse_upload_s(latency_s, problem_.node(node).service.transfer_s(v.uploaded_bytes));
    }
    spend(v, leg.flight_s);
    return v;
  }

  /// Every other visit: the shared medium, collection in flight, the random channel, faults.
  [[gnu::noinline]] Visit channel_visit(const State& state, int node) {
    Visit v;
    const LegFlight leg = fly_to(state, node, v);
    // What the node holds when the UAV arrives: the decision problem's service time at that instant.
    const double arrive_s = state.time_s + v.flight_s + v.ground_s;
    double upload_start_s = arrive_s;  // when the node's upload takes its buffer
    bool lone_upload = false;          // one transfer at the link's rate, as SimGrid carries it
    if (problem_.shares_medium()) {
      // The nodes in range upload with it, as the decision problem's shared hover says (no faults: the
      // scenario reader refuses [faults] with the shared medium).
      problem_.range_candidates(state, node, candidates_);
      const DecisionProblem::SharedHover hover = problem_.shared_hover(state, node, arrive_s, candidates_, v.range);
      v.hover_s = hover.hover_s;
      v.target_upload_s = hover.target_s;
    } else if (problem_.collects_in_flight()) {
      // The upload starts in range, on the way (model/in_flight.hpp), with what the node holds then.
      const InFlightUpload upload = problem_.in_flight_upload_of(state, leg.from_location, node, arrive_s);
      v.hover_s = upload.hover_s;
      v.upload_lead_s = upload.lead_s;
      v.in_flight_bytes = upload.in_flight_bytes;
      if (upload.end_s <= 0.0) v.in_flight_end_s = upload.end_s;
      upload_start_s -= upload.lead_s;
    } else if (random_channel_) {
      // The upload's own channel, drawn as the simulation draws it (the world's uploads counted alike); one
      // that would outlast the hover timeout is given up there.
      const UploadChannel link = draws_.draw(upload_, 0.0);
      v.upload_los = static_cast<std::int8_t>(link.los);
      v.hover_s = draws_.delivery_time_s(link, upload_++, problem_.upload_bytes_at(state, node, arrive_s),
                                         problem_.node(node).service.latency_s, problem_.hover_timeout_s());
      if (faults_ == nullptr && std::isinf(v.hover_s)) {
        v.hover_s = problem_.hover_timeout_s();
        v.failure = ServiceFailure::timeout;
      }
    } else {
      v.hover_s = problem_.service_time_s(state, node, arrive_s);  // what the fault plan delays or fails
      lone_upload = true;
    }
    v.uploaded_bytes = v.failure == ServiceFailure::none ? problem_.upload_bytes_at(state, node, upload_start_s) : 0.0;
    if (faults_ != nullptr) {
      const UploadOutcome upload = faults_->upload(node, clock_s_ - episode_start_s_, v.hover_s, problem_.hover_timeout_s());
      // A fault that delays or fails the upload: the hover is the fault's.
      lone_upload = lone_upload && upload.hover_s == v.hover_s && upload.failure == ServiceFailure::none;
      v.hover_s = upload.hover_s;
      v.failure = upload.failure;
      if (v.failure != ServiceFailure::none) v.uploaded_bytes = 0.0;
    }
    const NodeService& service = problem_.node(node).service;
    v.hover_s = lone_upload ? elapse_upload_s(service.latency_s, service.transfer_s(v.uploaded_bytes)) : elapse_s(v.hover_s);
    spend(v, leg.flight_s);
    return v;
  }

  /// Advances the clock by `duration_s` and returns the time that passed as the clock measures it,
  /// (t + d) - t: what the simulation measures of each flight, swap and hover with SimGrid's clock, so the
  /// two worlds' durations, energies and rewards are equal to the bit (d itself differs in the last bits
  /// unless t is 0).
  double elapse_s(double duration_s) {
    const double start_s = clock_s_;
    clock_s_ += duration_s;
    return clock_s_ - start_s;
  }

  /// Advances the clock over a lone upload and returns its duration as the simulation's clock measures it:
  /// SimGrid ends the route's latency first, then carries the bytes (NodeService::transfer_s), so its clock
  /// reads (t + latency) + transfer. The duration is model/radio.hpp's upload_time_s but for the last bits.
  double elapse_upload_s(double latency_s, double transfer_s) {
    const double start_s = clock_s_;
    clock_s_ += latency_s;
    clock_s_ += transfer_s;  // + 0 without data: the clock (>= 0) unchanged
    return clock_s_ - start_s;
  }

  const DecisionProblem& problem_;
  const FaultPlan* faults_;  // null: no faults
  UavBattery battery_;
  double clock_s_ = 0.0;
  double episode_start_s_ = 0.0;
  std::vector<int> candidates_;  // the shared medium's, reused from visit to visit
  bool random_channel_;          // uploads draw their channel ([radio] los, shadowing_db, fading)
  ChannelDraws draws_;
  std::uint64_t upload_ = 0;     // the uploads this world has started: each draw's number
  bool plain_;                   // every visit a plain_visit

  bool is_plain() const {
    return faults_ == nullptr && !random_channel_ && !problem_.shares_medium() && !problem_.collects_in_flight();
  }
};

}  // namespace uavsim
