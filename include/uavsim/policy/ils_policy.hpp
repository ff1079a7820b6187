#pragma once
// ils as a policy: it plans a tour with the iterated local search of uavsim/plan/ils.hpp at the first
// decision of an episode (and of each round in the rounds mode, whose priorities are new), over the nodes
// still waiting, from wherever the UAV is, then follows it. A visit that fails makes it plan again, from
// where the UAV then is, warm-started with what remained of its tour; so does any state its tour did not
// foresee (a node no longer waiting that it planned to visit next).
//
// The tour problem's legs are the decision problem's, with each node's service time as at the plan's start
// (DecisionProblem::leg_at_plan_start): exact without sensing; with sensing, the plan is the fixed-service
// approximation (info() says so), while the world measures every step as it is.

#include <string>
#include <utility>
#include <vector>

#include "uavsim/common/rng.hpp"
#include "uavsim/plan/ils.hpp"
#include "uavsim/policy/policy.hpp"

namespace uavsim {

/// Iterated local search planning, then following the plan; registered as "ils", options in [ils].
class IlsPolicy final : public Policy {
 public:
  /// Plans for `problem` with discount `gamma` and `settings` (checked); every draw from `rng`, which must
  /// outlive the policy.
  IlsPolicy(const DecisionProblem& problem, double gamma, const IlsSettings& settings, Rng& rng);

  void begin_episode(const EpisodeContext& context) override;
  int choose(const State& state) override;
  void observe(const Transition& transition) override;
  /// Plans made, time-limited plans, and which problem the plans solve.
  std::vector<std::pair<std::string, std::string>> info() const override;

  /// The planned tour from the last plan on: 0-based nodes still to visit, next first.
  std::vector<int> remaining_tour() const { return {tour_.begin() + static_cast<long>(next_), tour_.end()}; }
  /// The discounted return the last plan expected from its start.
  double planned_return() const { return planned_return_; }
  /// [ils] replan = true: plan again from the current state at every decision (what the world did so far,
  /// such as the random channel's upload times, feeds each plan), warm-started from the rest of the tour.
  void set_replan_every_decision(bool replan) { replan_every_decision_ = replan; }

 private:
  void plan(const State& state);

  const DecisionProblem& problem_;
  double gamma_;
  IlsSettings settings_;
  Rng& rng_;
  std::vector<int> tour_;  // 0-based nodes in planned order
  std::size_t next_ = 0;   // the next node of tour_ to visit
  bool replan_ = true;
  bool replan_every_decision_ = false;
  double planned_return_ = 0.0;
  long plans_ = 0;
  long time_limited_plans_ = 0;
  TourProblem scratch_;           // reused from plan to plan
  std::vector<int> local_to_node_;  // the tour problem's node i is the decision problem's local_to_node_[i]
};

}  // namespace uavsim
