#include "uavsim/policy/random_policy.hpp"

#include "uavsim/policy/action_selection.hpp"
#include "uavsim/policy/registry.hpp"

namespace uavsim {

int RandomPolicy::choose(const State& state) { return random_waiting_node(state, rng_); }

namespace {
const PolicyRegistrar kRandom{{"random", "a uniformly random waiting node at each decision", {},
                               [](const PolicyContext& c) { return std::make_unique<RandomPolicy>(c.rng); }}};
}  // namespace

}  // namespace uavsim
