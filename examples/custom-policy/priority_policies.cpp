// Two policies of the kind a researcher tries first against the paper's learners, as a uavsim plugin:
//
// - highest-priority-nearest: among the waiting nodes of the highest priority, the nearest. It serves
//   priorities strictly in order, paying in flight energy and in the waiting of the lower priorities.
// - priority-distance: the waiting node with the largest  sp_a - d_a / metres_per_level,  where d_a is the
//   distance to node a: one priority level is worth `metres_per_level` metres of flight. Near 0 it is the
//   paper's greedy baseline; very large, it approaches highest-priority-first.
//
// Neither learns. They use only the decision problem (uavsim/model) and the policy interface.

#include <algorithm>
#include <limits>
#include <memory>

#include "uavsim/policy/action_selection.hpp"
#include "uavsim/policy/plugin.hpp"

namespace {

class HighestPriorityNearest final : public uavsim::Policy {
 public:
  explicit HighestPriorityNearest(const uavsim::DecisionProblem& problem) : problem_(problem) {}

  int choose(const uavsim::State& state) override {
    int top = 0;
    uavsim::for_each_waiting(state, [&](int node) { top = std::max<int>(top, state.priority[node]); });
    return uavsim::best_waiting_node_by(state, [&](int node) {
      if (state.priority[node] != top) return -std::numeric_limits<double>::infinity();
      return -problem_.distance_m(state.location, node);
    });
  }

 private:
  const uavsim::DecisionProblem& problem_;
};

class PriorityDistance final : public uavsim::Policy {
 public:
  PriorityDistance(const uavsim::DecisionProblem& problem, double metres_per_level)
      : problem_(problem), metres_per_level_(metres_per_level) {}

  int choose(const uavsim::State& state) override {
    return uavsim::best_waiting_node_by(state, [&](int node) {
      return state.priority[node] - problem_.distance_m(state.location, node) / metres_per_level_;
    });
  }

 private:
  const uavsim::DecisionProblem& problem_;
  double metres_per_level_;
};

}  // namespace

// The plugin's entry point: uavsim calls it once, after checking the plugin was built for its version.
UAVSIM_POLICY_PLUGIN(registry) {
  registry.add({"highest-priority-nearest", "nearest among the waiting nodes of the highest priority (plugin)", {},
                [](const uavsim::PolicyContext& c) { return std::make_unique<HighestPriorityNearest>(c.problem); }});

  // An option becomes a key of the policy's own section: [priority_distance] metres_per_level in a
  // scenario file, --priority_distance.metres_per_level=... on the command line.
  registry.add({"priority-distance", "largest sp - distance / metres_per_level (plugin)",
                {{"metres_per_level", "100", "metres of flight one priority level is worth, > 0"}},
                [](const uavsim::PolicyContext& c) {
                  const double metres = c.options.real("metres_per_level", 1e-9, std::numeric_limits<double>::max());
                  return std::make_unique<PriorityDistance>(c.problem, metres);
                }});
}
