#include "uavsim/policy/tour_follower.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <utility>

namespace uavsim {

double PlanningBudget::plan_limit_s(bool first) const {
  if (!(total_s_ > 0.0)) return 0.0;
  const double left_s = std::max(0.0, total_s_ - used_s_);
  // A first plan shares what is left with the first plans still to come; a later one leaves them their share.
  const int sharers = std::max(1, first ? first_plans_left_ : first_plans_left_ + 1);
  return std::max(std::min(kPlanFloor_s, total_s_), left_s / sharers);
}

void PlanningBudget::spend(double elapsed_s, bool first) {
  used_s_ += elapsed_s;
  if (first && first_plans_left_ > 0) --first_plans_left_;
}

TourFollower::TourFollower(const DecisionProblem& problem, double gamma, double time_limit_s, Planner planner)
    : problem_(problem), gamma_(gamma), time_limit_s_(time_limit_s), planner_(std::move(planner)),
      budget_(std::make_shared<PlanningBudget>(time_limit_s, 1)) {
  if (!planner_) throw std::logic_error("a tour follower needs a planner");
}

void TourFollower::join_fleet(std::span<TourFollower* const> fleet, bool shared_pool) {
  if (fleet.empty()) return;
  auto budget = std::make_shared<PlanningBudget>(fleet.front()->time_limit_s_, 0);
  auto reserved = std::make_shared<std::vector<int>>(static_cast<std::size_t>(fleet.front()->problem_.node_count()), -1);
  const int k = static_cast<int>(fleet.size());
  for (int u = 0; u < k; ++u) {
    TourFollower& follower = *fleet[u];
    follower.budget_ = budget;
    budget->add_planner();
    follower.in_fleet_ = shared_pool;
    follower.fleet_index_ = u;
    follower.fleet_size_ = k;
    follower.reserved_ = reserved;
  }
}

void TourFollower::begin_episode() {
  tour_.clear();
  next_ = 0;
  replan_ = true;
  release_reservations();
}

void TourFollower::release_reservations() {
  if (!reserved_) return;
  for (int& r : *reserved_) {
    if (r == fleet_index_) r = -1;
  }
}

void TourFollower::plan(const State& state) {
  using WallClock = std::chrono::steady_clock;
  const WallClock::time_point start = WallClock::now();
  const bool first = plans_ == 0;
  // The waiting nodes as the tour problem's 0..m-1, and the rest of the current tour as its warm start.
  std::vector<int> node_to_local(problem_.node_count(), -1);
  local_to_node_.clear();
  // In a shared pool, the UAV plans over the waiting nodes that the other UAVs' plans have not reserved, if
  // they are at least its share (1/K of the nodes waiting), else over every waiting node.
  const int share_size = in_fleet_ ? (state.waiting_count + fleet_size_ - 1) / fleet_size_ : 0;
  if (in_fleet_) release_reservations();
  const bool share = in_fleet_ && [&] {
    int free = 0;
    for_each_waiting(state, [&](int node) { free += (*reserved_)[node] < 0 ? 1 : 0; });
    return free >= share_size;
  }();
  for_each_waiting(state, [&](int node) {
    if (share && (*reserved_)[node] >= 0) return;
    node_to_local[node] = static_cast<int>(local_to_node_.size());
    local_to_node_.push_back(node);
  });
  const int m = static_cast<int>(local_to_node_.size());
  std::vector<int> warm;
  for (std::size_t k = next_; k < tour_.size(); ++k) {
    if (node_to_local[tour_[k]] >= 0) warm.push_back(node_to_local[tour_[k]]);
  }
  if (static_cast<int>(warm.size()) != m) warm.clear();  // the old tour does not cover the waiting set

  TourProblem& p = scratch_;
  p.node_count = m;
  p.weights = problem_.weights();
  p.gamma = gamma_;
  p.priority.resize(m);
  p.time_s.resize(static_cast<std::size_t>(m + 1) * m);
  p.energy_j.resize(p.time_s.size());
  for (int i = 0; i < m; ++i) p.priority[i] = state.priority[local_to_node_[i]];
  for (int from = 0; from <= m; ++from) {
    const int location = from == 0 ? state.location : local_to_node_[from - 1] + 1;
    for (int to = 0; to < m; ++to) {
      const Leg leg = problem_.leg_at_plan_start(state, location, local_to_node_[to]);
      p.time_s[static_cast<std::size_t>(from) * m + to] = leg.duration_s();
      p.energy_j[static_cast<std::size_t>(from) * m + to] = leg.energy_j;
    }
  }
  // This plan's share of the run's budget, less what building its problem took.
  double limit_s = budget_->plan_limit_s(first);
  if (limit_s > 0.0) {
    const double built_s = std::chrono::duration<double>(WallClock::now() - start).count();
    limit_s = std::max(std::min(PlanningBudget::kPlanFloor_s, limit_s), limit_s - built_s);
  }
  const PlannedTour result = planner_(PlanRequest{p, state, local_to_node_, warm, limit_s});
  budget_->spend(std::chrono::duration<double>(WallClock::now() - start).count(), first);
  tour_.clear();
  for (int local : result.order) tour_.push_back(local_to_node_[local]);
  if (in_fleet_) {
    // The UAV keeps the start of its tour, its share, and reserves it: the others plan around it.
    if (tour_.size() > static_cast<std::size_t>(share_size)) tour_.resize(static_cast<std::size_t>(share_size));
    for (int node : tour_) (*reserved_)[node] = fleet_index_;
  }
  next_ = 0;
  planned_ = tour_.size();
  visited_ = 0;
  planned_return_ = result.planned_return;
  ++plans_;
  time_limited_plans_ += result.time_limit_hit;
  replan_ = false;
}

int TourFollower::choose(const State& state) {
  if (in_fleet_ && !replan_ && !replan_every_decision_) {
    // The nodes the other UAVs took leave the tour; what remains of it is still a tour of what it covers.
    while (next_ < tour_.size() && !DecisionProblem::is_waiting(state, tour_[next_])) ++next_;
    std::size_t left = 0;
    for (std::size_t k = next_; k < tour_.size(); ++k) left += DecisionProblem::is_waiting(state, tour_[k]) ? 1 : 0;
    const std::size_t still_planned = planned_ - visited_;  // what the tour had left to visit, as planned
    if (2 * left <= still_planned) replan_ = true;
  }
  if (replan_ || replan_every_decision_ || next_ >= tour_.size() || !DecisionProblem::is_waiting(state, tour_[next_])) {
    plan(state);
  }
  ++visited_;
  return tour_[next_++];
}

void TourFollower::observe(const Transition& transition) {
  if (transition.end == ServiceEnd::failed) replan_ = true;
}

}  // namespace uavsim
