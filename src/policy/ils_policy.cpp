#include "uavsim/policy/ils_policy.hpp"

#include <stdexcept>

#include "uavsim/common/errors.hpp"
#include "uavsim/common/text.hpp"
#include "uavsim/policy/registry.hpp"

namespace uavsim {

IlsPolicy::IlsPolicy(const DecisionProblem& problem, double gamma, const IlsSettings& settings, Rng& rng)
    : problem_(problem), gamma_(gamma), settings_(settings), rng_(rng) {
  try {
    check_ils_settings(settings_);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
}

void IlsPolicy::begin_episode(const EpisodeContext&) {
  tour_.clear();
  next_ = 0;
  replan_ = true;
}

void IlsPolicy::plan(const State& state) {
  // The waiting nodes as the tour problem's 0..m-1, and the rest of the current tour as its warm start.
  std::vector<int> node_to_local(problem_.node_count(), -1);
  local_to_node_.clear();
  for_each_waiting(state, [&](int node) {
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
  const IlsResult result = plan_ils(p, settings_, rng_, warm);
  tour_.clear();
  for (int local : result.order) tour_.push_back(local_to_node_[local]);
  next_ = 0;
  planned_return_ = result.discounted_return;
  ++plans_;
  time_limited_plans_ += result.time_limit_hit;
  replan_ = false;
}

int IlsPolicy::choose(const State& state) {
  if (replan_ || replan_every_decision_ || next_ >= tour_.size() || !DecisionProblem::is_waiting(state, tour_[next_])) {
    plan(state);
  }
  return tour_[next_++];
}

void IlsPolicy::observe(const Transition& transition) {
  if (transition.end == ServiceEnd::failed) replan_ = true;
}

std::vector<std::pair<std::string, std::string>> IlsPolicy::info() const {
  std::vector<std::pair<std::string, std::string>> out{{"plans", std::to_string(plans_)},
                                                       {"time_limited_plans", std::to_string(time_limited_plans_)}};
  out.emplace_back("solved", problem_.fixed_service()
                                 ? "iterated local search on the discounted return (not proven optimal)"
                                 : "iterated local search on the fixed-service problem: nodes sense, and each plan "
                                   "uses every node's service time at the plan's start");
  return out;
}

namespace {
const PolicyRegistrar kIls{
    {"ils",
     "iterated local search (GILS-RVND: swap, 2-opt, reinsertion, Or-opt) planning the tour, replanning after a "
     "failed visit",
     {PolicyOption::integer("iterations", "0",
                            "I_ILS: iterations without improvement before a restart (0: automatic, min(n, 25))", 0,
                            1000000000),
      PolicyOption::integer("restarts", "0",
                            "I_max: restarts, each a randomized greedy construction (0: automatic, 10 up to 25 nodes, 4 "
                            "from 63)",
                            0, 1000000000),
      PolicyOption::real("time_limit_s", "2",
                         "wall-clock cap of one plan, s (0: none); a plan it cuts short depends on the machine",
                         Bounds{0.0, 1e9}),
      PolicyOption::choice("replan", "false",
                           "true: plan again from the current state at every decision; false: plan once, again after "
                           "a failed visit",
                           {"false", "true"})},
     [](const PolicyContext& c) {
       IlsSettings settings;
       settings.iterations = static_cast<int>(c.options.integer("iterations"));
       settings.restarts = static_cast<int>(c.options.integer("restarts"));
       settings.time_limit_s = c.options.real("time_limit_s");
       auto ils = std::make_unique<IlsPolicy>(c.problem, c.learning.gamma, settings, c.rng);
       ils->set_replan_every_decision(c.options.choice("replan") == "true");
       return ils;
     }}};
}  // namespace

}  // namespace uavsim
