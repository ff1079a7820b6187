#pragma once
// The decision problem as a world: every visit takes exactly the analytic leg. No SimGrid: this is the
// offline trainer's world and the reference the simulation is tested against.

#include "uavsim/model/decision_problem.hpp"
#include "uavsim/run/world.hpp"

namespace uavsim {

/// The analytic world: each visit is DecisionProblem::leg; the clock advances by its duration.
class ModelWorld final : public World {
 public:
  /// The world of `problem`, its clock at 0.
  explicit ModelWorld(const DecisionProblem& problem) : problem_(problem) {}
  void reset() override {}
  double now_s() const override { return clock_s_; }
  Visit visit(int from_location, int node) override {
    const Leg& leg = problem_.leg(from_location, node);
    clock_s_ += leg.duration_s();
    Visit v;
    v.distance_m = leg.distance_m;
    v.flight_s = leg.flight_s;
    v.hover_s = leg.hover_s;
    v.energy_j = leg.energy_j;
    return v;
  }

 private:
  const DecisionProblem& problem_;
  double clock_s_ = 0.0;
};

}  // namespace uavsim
