#pragma once
// The World of the UAV actor: each visit flies (simulated time advances by distance / speed), then hovers
// over the node while the node's actor uploads through SimGrid's network. Energy is P(V) over the
// measured flight time plus P(0) over the measured hover. Call visit() from the UAV's actor only.

#include <vector>

#include "uavsim/model/decision_problem.hpp"
#include "uavsim/run/world.hpp"
#include "uavsim/sim/sensor_node.hpp"

namespace uavsim {

/// The World of the UAV's actor: flights as simulated time, uploads through SimGrid's network.
class SimulatedWorld final : public World {
 public:
  /// Visits of `problem`'s nodes, node i being `nodes[i]`.
  SimulatedWorld(const DecisionProblem& problem, std::vector<SensorNode*> nodes) : problem_(problem), nodes_(std::move(nodes)) {}

  void reset() override;
  double now_s() const override;
  Visit visit(int from_location, int node) override;

 private:
  const DecisionProblem& problem_;
  std::vector<SensorNode*> nodes_;
};

}  // namespace uavsim
