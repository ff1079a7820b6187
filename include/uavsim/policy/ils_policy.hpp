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
//
// [ils] time_limit_s is the budget of the whole run's planning (PlanningBudget), not of one plan: every
// plan of the policy's run (every decision's with replan = true, every round's, every UAV's in a fleet)
// draws on it. In a fleet (join_fleet) the UAVs' instances share one budget. In a shared pool the UAVs
// plan around each other: a UAV plans its tour over the waiting nodes that the others' plans have not
// reserved (over every waiting node if those are fewer than its share), keeps the start of the tour, its
// share ceil(W / K) of the W nodes waiting, and reserves it; it follows that share past the nodes another
// UAV took anyway, and plans again when it has served it, when the others took at least half of what it
// still had to visit, or after a failed visit. Between two of its plans the pool then loses at least half
// a share, W / (2K) nodes: with no failed visit and no node given back to the pool (the shared medium's
// failed uploads in range), a UAV makes at most 1 + floor(ln n / -ln(1 - 1/(2K))) plans an episode.

#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "uavsim/common/rng.hpp"
#include "uavsim/plan/ils.hpp"
#include "uavsim/policy/policy.hpp"

namespace uavsim {

/// The wall-clock budget of a run's planning ([ils] time_limit_s), shared by the planners of a fleet's UAVs.
/// A plan may use what is left of it divided among the planners that have yet to make their first plan,
/// itself included when this is its first (so that every UAV's first plan gets a fair share), and never
/// less than the floor, min(1 ms, the budget): a plan always builds its first tour (the warm start or the
/// greedy construction) and searches at least that long. A budget of 0: no limit.
class PlanningBudget {
 public:
  /// The budget `total_s` (0: none) for `planners` planners (a fleet's UAVs; 1 for one UAV).
  PlanningBudget(double total_s, int planners) : total_s_(total_s), first_plans_left_(planners) {}
  /// The time limit of a plan about to start (0: none); `first` whether it is its planner's first.
  double plan_limit_s(bool first) const;
  /// Records a plan that took `elapsed_s` of wall-clock time.
  void spend(double elapsed_s, bool first);
  double total_s() const { return total_s_; }  ///< the run's budget (0: none)
  double used_s() const { return used_s_; }    ///< what the plans took so far
  /// A planner more (a fleet's next UAV) drawing on this budget.
  void add_planner() { ++first_plans_left_; }

 private:
  double total_s_;
  int first_plans_left_;
  double used_s_ = 0.0;
};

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
  /// The instances of one policy's run in a fleet, one per UAV in the UAVs' order (K >= 2): they plan within
  /// one budget (the first's settings'), and in a `shared_pool` each plans over its share of the pool and
  /// follows its tour past the nodes the others take (the file's comment says when it plans again).
  static void join_fleet(std::span<IlsPolicy* const> fleet, bool shared_pool);
  /// The run's planning budget this instance draws on (shared in a fleet).
  const PlanningBudget& budget() const { return *budget_; }

 private:
  void plan(const State& state);
  void release_reservations();  // a shared pool: the nodes this UAV reserved are anyone's again

  const DecisionProblem& problem_;
  double gamma_;
  IlsSettings settings_;
  Rng& rng_;
  std::vector<int> tour_;  // 0-based nodes in planned order
  std::size_t next_ = 0;   // the next node of tour_ to visit
  bool replan_ = true;
  bool replan_every_decision_ = false;
  bool in_fleet_ = false;         // join_fleet with a shared pool: other UAVs take nodes of the tour
  int fleet_index_ = 0;           // this UAV's, in the fleet
  int fleet_size_ = 1;            // K
  std::shared_ptr<std::vector<int>> reserved_;  // per node: the UAV whose plan reserved it, or -1
  std::size_t planned_ = 0;       // nodes the last plan covered
  std::size_t visited_ = 0;       // of them, those this UAV has visited since
  std::shared_ptr<PlanningBudget> budget_;
  double planned_return_ = 0.0;
  long plans_ = 0;
  long time_limited_plans_ = 0;
  TourProblem scratch_;           // reused from plan to plan
  std::vector<int> local_to_node_;  // the tour problem's node i is the decision problem's local_to_node_[i]
};

}  // namespace uavsim
