#pragma once
// The decision problem as a world: every visit takes exactly the analytic leg. No SimGrid: this is the
// offline trainer's world and the reference the simulation is tested against. Given a fault plan, a visit
// meets the plan's faults as FaultPlan::upload() predicts them (times from the start of each episode).

#include "uavsim/model/decision_problem.hpp"
#include "uavsim/model/faults.hpp"
#include "uavsim/run/world.hpp"

namespace uavsim {

/// The analytic world: each visit is DecisionProblem::leg; the clock advances by its duration.
class ModelWorld final : public World {
 public:
  /// The world of `problem`, its clock at 0. Given `faults` (not empty), visits meet them (not owned).
  explicit ModelWorld(const DecisionProblem& problem, const FaultPlan* faults = nullptr)
      : problem_(problem), faults_(faults != nullptr && !faults->empty() ? faults : nullptr) {}
  void reset() override { episode_start_s_ = clock_s_; }
  double now_s() const override { return clock_s_; }
  Visit visit(int from_location, int node) override {
    const Leg& leg = problem_.leg(from_location, node);
    Visit v;
    v.distance_m = leg.distance_m;
    v.flight_s = leg.flight_s;
    v.hover_s = leg.hover_s;
    v.energy_j = leg.energy_j;
    if (faults_ != nullptr) {
      const double arrive_s = clock_s_ - episode_start_s_ + leg.flight_s;
      const UploadOutcome upload = faults_->upload(node, arrive_s, leg.hover_s, problem_.hover_timeout_s());
      v.hover_s = upload.hover_s;
      v.failure = upload.failure;
      v.energy_j = problem_.energy_j(v.flight_s, v.hover_s);
    }
    clock_s_ += v.flight_s + v.hover_s;
    return v;
  }

 private:
  const DecisionProblem& problem_;
  const FaultPlan* faults_;  // null: no faults
  double clock_s_ = 0.0;
  double episode_start_s_ = 0.0;
};

}  // namespace uavsim
