#pragma once
// A planning policy's mechanism, shared by every policy that plans a whole tour and follows it (ils, and
// ddqn with [ddqn] search_width > 1): it plans at the first decision of an episode (and of each round in the
// rounds mode, whose priorities are new), over the nodes still waiting, from wherever the UAV is, then
// follows the plan. A visit that fails makes it plan again, from where the UAV then is, warm-started with
// what remained of its tour; so does any state its tour did not foresee (a node no longer waiting that it
// planned to visit next).
//
// The tour problem's legs are the decision problem's, with each node's service time as at the plan's start
// (DecisionProblem::leg_at_plan_start): exact without sensing; with sensing, the plan is the fixed-service
// approximation, while the world measures every step as it is.
//
// The time limit is the budget of the whole run's planning (PlanningBudget), not of one plan: every plan of
// the policy's run (every decision's with replan-every-decision, every round's, every UAV's in a fleet)
// draws on it. In a fleet (join_fleet) the UAVs' followers share one budget. In a shared pool the UAVs plan
// around each other: a UAV plans its tour over the waiting nodes that the others' plans have not reserved
// (over every waiting node if those are fewer than its share), keeps the start of the tour, its share
// ceil(W / K) of the W nodes waiting, and reserves it; it follows that share past the nodes another UAV took
// anyway, and plans again when it has served it, when the others took at least half of what it still had to
// visit, or after a failed visit. Between two of its plans the pool then loses at least half a share,
// W / (2K) nodes: with no failed visit and no node given back to the pool (the shared medium's failed
// uploads in range), a UAV makes at most 1 + floor(ln n / -ln(1 - 1/(2K))) plans an episode.
//
// What plans the tour is the policy's: a Planner, called with the tour problem over the nodes planned for.

#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "uavsim/model/decision_problem.hpp"
#include "uavsim/plan/tour_problem.hpp"
#include "uavsim/policy/policy.hpp"

namespace uavsim {

/// The wall-clock budget of a run's planning ([ils] time_limit_s, [ddqn] search_time_s), shared by the
/// planners of a fleet's UAVs. A plan may use what is left of it divided among the planners that have yet to
/// make their first plan, itself included when this is its first (so that every UAV's first plan gets a fair
/// share), and never less than the floor, min(1 ms, the budget): a plan always builds its first tour (the
/// warm start or the first construction) and searches at least that long. A budget of 0: no limit.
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
  /// The least a plan may search, s: its first tour is always built, and a search this short costs little more.
  static constexpr double kPlanFloor_s = 0.001;

 private:
  double total_s_;
  int first_plans_left_;
  double used_s_ = 0.0;
};

/// What a Planner is given: the tour problem over the nodes it plans for (local 0..m-1), the state it plans
/// from, which node each local one is, a warm start (a permutation of 0..m-1: the rest of the previous tour,
/// or empty), and its time limit (0: none).
struct PlanRequest {
  const TourProblem& problem;          ///< over the nodes planned for, local 0..m-1, from the UAV's location
  const State& state;                  ///< the decision's state (its waiting set may hold more nodes)
  std::span<const int> local_to_node;  ///< the decision problem's node of each local one
  std::span<const int> warm_start;     ///< the rest of the previous tour, local; empty if none covers them
  double time_limit_s;                 ///< this plan's share of the run's budget, s (0: none)
};

/// What a Planner returns: the tour in local nodes, the discounted return it expects, and whether the time
/// limit cut it short.
struct PlannedTour {
  std::vector<int> order;        ///< the tour, local nodes in the order of service
  double planned_return = 0.0;   ///< the discounted return it expects, from the plan's state
  bool time_limit_hit = false;   ///< whether the time limit cut the plan short
};

/// Plans a tour, follows it, replans when it must (the file's comment). One per policy instance.
class TourFollower {
 public:
  /// What plans: the policy's search over a request.
  using Planner = std::function<PlannedTour(const PlanRequest&)>;
  /// Follows the tours `planner` plans for `problem` (which must outlive it) under discount `gamma`, within a
  /// run's planning budget of `time_limit_s` (0: none).
  TourFollower(const DecisionProblem& problem, double gamma, double time_limit_s, Planner planner);

  /// A new episode or round: the next decision plans.
  void begin_episode();
  /// The next node of the tour, after planning if the file's comment says it must.
  int choose(const State& state);
  /// After a step: a failed visit makes the next decision plan again.
  void observe(const Transition& transition);

  /// The planned tour from the last plan on: 0-based nodes still to visit, next first.
  std::vector<int> remaining_tour() const { return {tour_.begin() + static_cast<long>(next_), tour_.end()}; }
  /// The discounted return the last plan expected from its start.
  double planned_return() const { return planned_return_; }
  /// Plan again from the current state at every decision, warm-started from the rest of the tour.
  void set_replan_every_decision(bool replan) { replan_every_decision_ = replan; }
  /// The followers of one policy's run in a fleet, one per UAV in the UAVs' order (K >= 2): they plan within
  /// one budget (the first's), and in a `shared_pool` each plans over its share of the pool and follows its
  /// tour past the nodes the others take (the file's comment says when it plans again).
  static void join_fleet(std::span<TourFollower* const> fleet, bool shared_pool);
  /// The run's planning budget this follower draws on (shared in a fleet).
  const PlanningBudget& budget() const { return *budget_; }
  long plans() const { return plans_; }                            ///< plans made
  long time_limited_plans() const { return time_limited_plans_; }  ///< of them, cut short by the time limit

 private:
  void plan(const State& state);
  void release_reservations();  // a shared pool: the nodes this UAV reserved are anyone's again

  const DecisionProblem& problem_;
  double gamma_;
  double time_limit_s_;
  Planner planner_;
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
  TourProblem scratch_;             // reused from plan to plan
  std::vector<int> local_to_node_;  // the tour problem's node i is the decision problem's local_to_node_[i]
};

/// A policy that plans tours with a TourFollower (ils; ddqn when it searches): a fleet joins its UAVs'
/// followers (uavsim/sim/fleet.cpp).
class FollowsTours {
 public:
  /// The follower, or null when this instance does not plan (ddqn with search_width = 1).
  virtual TourFollower* tour_follower() = 0;

 protected:
  ~FollowsTours() = default;
};

}  // namespace uavsim
