#pragma once
// ils as a policy: it plans a tour with the iterated local search of uavsim/plan/ils.hpp and follows it, with
// the mechanism every planning policy shares (uavsim/policy/tour_follower.hpp: when it plans and replans,
// the run's time budget, a fleet's shared pool).
//
// The tour problem's legs are the decision problem's, with each node's service time as at the plan's start
// (DecisionProblem::leg_at_plan_start): exact without sensing; with sensing, the plan is the fixed-service
// approximation (info() says so), while the world measures every step as it is.
//
// [ils] time_limit_s is the budget of the whole run's planning (PlanningBudget), not of one plan.

#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "uavsim/common/rng.hpp"
#include "uavsim/plan/ils.hpp"
#include "uavsim/policy/policy.hpp"
#include "uavsim/policy/tour_follower.hpp"

namespace uavsim {

/// Iterated local search planning, then following the plan; registered as "ils", options in [ils].
class IlsPolicy final : public Policy, public FollowsTours {
 public:
  /// Plans for `problem` with discount `gamma` and `settings` (checked); every draw from `rng`, which must
  /// outlive the policy.
  IlsPolicy(const DecisionProblem& problem, double gamma, const IlsSettings& settings, Rng& rng);
  IlsPolicy(const IlsPolicy&) = delete;  // its follower calls back into it
  IlsPolicy& operator=(const IlsPolicy&) = delete;

  void begin_episode(const EpisodeContext&) override { follower_.begin_episode(); }
  int choose(const State& state) override { return follower_.choose(state); }
  void observe(const Transition& transition) override { follower_.observe(transition); }
  /// Plans made, time-limited plans, and which problem the plans solve.
  std::vector<std::pair<std::string, std::string>> info() const override;
  TourFollower* tour_follower() override { return &follower_; }

  /// The planned tour from the last plan on: 0-based nodes still to visit, next first.
  std::vector<int> remaining_tour() const { return follower_.remaining_tour(); }
  /// The discounted return the last plan expected from its start.
  double planned_return() const { return follower_.planned_return(); }
  /// [ils] replan = true: plan again from the current state at every decision (what the world did so far,
  /// such as the random channel's upload times, feeds each plan), warm-started from the rest of the tour.
  void set_replan_every_decision(bool replan) { follower_.set_replan_every_decision(replan); }
  /// The instances of one policy's run in a fleet, one per UAV in the UAVs' order (K >= 2): TourFollower's.
  static void join_fleet(std::span<IlsPolicy* const> fleet, bool shared_pool);
  /// The run's planning budget this instance draws on (shared in a fleet).
  const PlanningBudget& budget() const { return follower_.budget(); }

 private:
  PlannedTour plan(const PlanRequest& request);

  const DecisionProblem& problem_;
  IlsSettings settings_;
  Rng& rng_;
  TourFollower follower_;
};

}  // namespace uavsim
