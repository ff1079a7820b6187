#include "uavsim/policy/ils_policy.hpp"

#include <algorithm>
#include <stdexcept>

#include "uavsim/common/errors.hpp"
#include "uavsim/common/text.hpp"
#include "uavsim/policy/registry.hpp"

namespace uavsim {

namespace {
IlsSettings checked(const IlsSettings& settings) {
  try {
    check_ils_settings(settings);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  return settings;
}
}  // namespace

IlsPolicy::IlsPolicy(const DecisionProblem& problem, double gamma, const IlsSettings& settings, Rng& rng)
    : problem_(problem), settings_(checked(settings)), rng_(rng),
      follower_(problem, gamma, settings_.time_limit_s, [this](const PlanRequest& r) { return plan(r); }) {}

void IlsPolicy::join_fleet(std::span<IlsPolicy* const> fleet, bool shared_pool) {
  std::vector<TourFollower*> followers;
  for (IlsPolicy* ils : fleet) followers.push_back(&ils->follower_);
  TourFollower::join_fleet(followers, shared_pool);
}

PlannedTour IlsPolicy::plan(const PlanRequest& request) {
  IlsSettings settings = settings_;
  if (request.time_limit_s > 0.0) settings.time_limit_s = request.time_limit_s;
  IlsResult result = plan_ils(request.problem, settings, rng_, request.warm_start);
  return {std::move(result.order), result.discounted_return, result.time_limit_hit};
}

std::vector<std::pair<std::string, std::string>> IlsPolicy::info() const {
  std::vector<std::pair<std::string, std::string>> out{{"plans", std::to_string(follower_.plans())},
                                                       {"time_limited_plans", std::to_string(follower_.time_limited_plans())}};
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
                         "wall-clock budget of the run's planning, s, shared by its plans (a fleet's UAVs' too; 0: "
                         "none); a plan it cuts short depends on the machine",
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
