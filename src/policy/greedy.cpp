#include "uavsim/policy/greedy.hpp"

#include "uavsim/policy/action_selection.hpp"
#include "uavsim/policy/registry.hpp"

namespace uavsim {

int GreedyPolicy::choose(const State& state) {
  return best_waiting_node_by(state, [&](int node) { return -problem_.distance_m(state.location, node); });
}

namespace {
const PolicyRegistrar kGreedy{{"greedy", "nearest waiting node, ties to the lowest index (the paper's Algorithm 2)", {},
                               [](const PolicyContext& c) { return std::make_unique<GreedyPolicy>(c.problem); }}};
}  // namespace

}  // namespace uavsim
