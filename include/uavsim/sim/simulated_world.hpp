#pragma once
// The World of the UAV actor: each visit flies (simulated time advances by distance / speed), then hovers
// over the node while the node's actor uploads through SimGrid's network. Energy is P(V) over the
// measured flight time plus P(0) over the measured hover. The UAV waits at most the problem's
// hover_timeout_s for the upload: a receive that times out, or fails (the node's host or link went off),
// ends the hover there and makes the visit a failed step. The UAV's battery (UavBattery) is drawn down by
// what each step measured; a step that could strand the UAV starts with a flight home and a battery swap
// on the ground. Call visit(), fly_home() and wait_s() from the UAV's actor only.
//
// The shared medium (radio.range_m > 0): arrived over a node, the UAV takes, besides its upload, those of
// the nodes the decision problem's shared hover takes among the candidates in range (DecisionProblem::
// shared_hover: the one rule), each over its own link set to the channel's rate from where the UAV hovers,
// all through the UAV's receiver link, which SimGrid shares among them; it hovers until the last ends. In a
// fleet, a candidate must still be free on the claim board when the UAV arrives (set_range_claims).
//
// The random channel ([radio] los, shadowing_db, fading): each upload draws its link when the UAV asks for it
// (the n-th upload of this world gets the n-th draw, as in the model world), and the node's transmitter
// sets its link's bandwidth block by block (SensorNode, UploadLinkPlan).

#include <simgrid/forward.h>

#include <cstdint>
#include <functional>
#include <vector>

#include "uavsim/model/decision_problem.hpp"
#include "uavsim/model/random_channel.hpp"
#include "uavsim/model/uav_battery.hpp"
#include "uavsim/run/world.hpp"
#include "uavsim/sim/co_channel_medium.hpp"
#include "uavsim/sim/fault_injector.hpp"
#include "uavsim/sim/sensor_node.hpp"

namespace uavsim {

/// The World of the UAV's actor: flights as simulated time, uploads through SimGrid's network.
class SimulatedWorld final : public World {
 public:
  /// Visits of `problem`'s nodes, node i being `nodes[i]`; `faults` (null: none) is restarted with every
  /// episode (not owned).
  /// `uav` (0-based) is the fleet's UAV it flies: its random channel's draws are its own.
  SimulatedWorld(const DecisionProblem& problem, std::vector<SensorNode*> nodes, FaultInjector* faults = nullptr,
                 int uav = 0)
      : problem_(problem), nodes_(std::move(nodes)), faults_(faults), battery_(problem.uav_battery()),
        draws_(problem.config().channel, uav) {}

  void reset() override;
  double now_s() const override;
  Visit visit(const State& state, int node) override;
  Visit fly_home(int location) override;
  void wait_s(double duration_s) override;
  NodeReading read_node(int node) override;
  void restart_channel_draws() override { upload_ = 0; }

  /// What is left in the UAV's battery.
  double battery_remaining_j() const { return battery_.remaining_j(); }

  /// A fresh battery, nothing else (a fleet's other UAVs: the nodes are reset once per episode).
  void reset_battery() { battery_.swap(); }
  /// Numbers the visits' requests with `counter` (shared by a fleet's worlds, so that two UAVs never ask a
  /// node for the same visit number); by default the world's own.
  void share_visit_counter(std::uint64_t* counter) { visit_counter_ = counter; }
  /// The shared medium and the random channel: node i's own link (its bandwidth set to the channel's rate
  /// from where the UAV hovers before each upload, or by the node block by block under the random channel).
  void set_radio_links(std::vector<simgrid::s4u::Link*> links) { radio_links_ = std::move(links); }
  /// The shared medium in a fleet: `available(node)` says whether a node in range is still free for this
  /// UAV at its arrival, `claim(node)` takes it. Without them, every candidate waiting in the state is.
  void set_range_claims(std::function<bool(int)> available, std::function<void(int)> claim) {
    range_available_ = std::move(available);
    range_claim_ = std::move(claim);
  }
  /// Co-channel interference in a fleet: this UAV receives on channel `channel_index` of `medium` (not owned),
  /// which sets the rates of the uploads under way whenever one starts or ends.
  void set_co_channel(CoChannelMedium* medium, int channel_index) {
    co_channel_ = medium;
    channel_index_ = channel_index;
  }

 private:
  /// Collection in flight: the flight of `distance_m` to `node` with its upload from within range, then the
  /// hover for what is left; adds the leg's flight to `v.flight_s` and fills its hover, upload and energy.
  void fly_collecting(int node, double distance_m, Visit& v);
  /// The hover over `node` with the uploads in range `v.range` (already chosen and claimed).
  void hover_sharing(int node, double arrive_s, Visit& v);

  const DecisionProblem& problem_;
  std::vector<SensorNode*> nodes_;
  FaultInjector* faults_;
  UavBattery battery_;
  std::uint64_t visits_ = 0;  // numbers each visit's request, checked against the node's report
  std::uint64_t* visit_counter_ = &visits_;
  std::vector<simgrid::s4u::Link*> radio_links_;
  std::function<bool(int)> range_available_;
  std::function<void(int)> range_claim_;
  std::vector<int> candidates_;  // scratch
  ChannelDraws draws_;           // the random channel's, for this UAV
  std::uint64_t upload_ = 0;     // the uploads this world has started: each draw's number
  CoChannelMedium* co_channel_ = nullptr;  // [radio] channels >= 1 in a fleet
  int channel_index_ = 0;
};

}  // namespace uavsim
