#pragma once
// The World of the UAV actor: each visit flies (simulated time advances by distance / speed), then hovers
// over the node while the node's actor uploads through SimGrid's network. Energy is P(V) over the
// measured flight time plus P(0) over the measured hover. The UAV waits at most the problem's
// hover_timeout_s for the upload: a receive that times out, or fails (the node's host or link went off),
// ends the hover there and makes the visit a failed step. The UAV's battery (UavBattery) is drawn down by
// what each step measured; a step that could strand the UAV starts with a flight home and a battery swap
// on the ground. Call visit(), fly_home() and wait_s() from the UAV's actor only.

#include <cstdint>
#include <vector>

#include "uavsim/model/decision_problem.hpp"
#include "uavsim/model/uav_battery.hpp"
#include "uavsim/run/world.hpp"
#include "uavsim/sim/fault_injector.hpp"
#include "uavsim/sim/sensor_node.hpp"

namespace uavsim {

/// The World of the UAV's actor: flights as simulated time, uploads through SimGrid's network.
class SimulatedWorld final : public World {
 public:
  /// Visits of `problem`'s nodes, node i being `nodes[i]`; `faults` (null: none) is restarted with every
  /// episode (not owned).
  SimulatedWorld(const DecisionProblem& problem, std::vector<SensorNode*> nodes, FaultInjector* faults = nullptr)
      : problem_(problem), nodes_(std::move(nodes)), faults_(faults), battery_(problem.uav_battery()) {}

  void reset() override;
  double now_s() const override;
  Visit visit(const State& state, int node) override;
  Visit fly_home(int location) override;
  void wait_s(double duration_s) override;
  NodeReading read_node(int node) override;

  /// What is left in the UAV's battery.
  double battery_remaining_j() const { return battery_.remaining_j(); }

 private:
  const DecisionProblem& problem_;
  std::vector<SensorNode*> nodes_;
  FaultInjector* faults_;
  UavBattery battery_;
  std::uint64_t visits_ = 0;  // numbers each visit's request, checked against the node's report
};

}  // namespace uavsim
