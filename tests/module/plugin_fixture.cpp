// Plugins for the loader's tests, one per UAVSIM_FIXTURE_* macro: a good one, and one for each way a
// plugin can be refused. The good one's policy serves the nodes in index order, ascending or descending
// ([fixture_index] order), so that a test can tell from the output that it ran and read its option.

#include "uavsim/policy/action_selection.hpp"
#include "uavsim/policy/plugin.hpp"

#if !defined(UAVSIM_FIXTURE_NO_SYMBOLS)

namespace {

class IndexOrder final : public uavsim::Policy {
 public:
  explicit IndexOrder(bool descending) : descending_(descending) {}
  int choose(const uavsim::State& state) override {
    return uavsim::best_waiting_node_by(state, [&](int node) { return descending_ ? node : -node; });
  }

 private:
  bool descending_;
};

[[maybe_unused]] uavsim::PolicyInfo index_order(std::string name) {
  return {std::move(name), "nodes in index order (a test fixture)", {{"order", "descending", "ascending or descending"}},
          [](const uavsim::PolicyContext& c) {
            return std::make_unique<IndexOrder>(c.options.choice("order", {"ascending", "descending"}) == "descending");
          }};
}

}  // namespace

#endif

#if defined(UAVSIM_FIXTURE_GOOD)
UAVSIM_POLICY_PLUGIN(registry) { registry.add(index_order("fixture-index")); }

#elif defined(UAVSIM_FIXTURE_CLASH)
// The first name is free, the second is a built-in's: the loader must register neither.
UAVSIM_POLICY_PLUGIN(registry) {
  registry.add(index_order("fixture-before-clash"));
  registry.add(index_order("greedy"));
}

#elif defined(UAVSIM_FIXTURE_BAD_NAME)
UAVSIM_POLICY_PLUGIN(registry) { registry.add(index_order("Fixture Index")); }

#elif defined(UAVSIM_FIXTURE_EMPTY)
UAVSIM_POLICY_PLUGIN(registry) { (void)registry; }

#elif defined(UAVSIM_FIXTURE_OTHER_ABI)
// Built "for another version": the ABI symbol lies, as a plugin built against uavsim 0.999 would say.
extern "C" __attribute__((visibility("default"))) int uavsim_plugin_abi_version() { return 999; }
extern "C" __attribute__((visibility("default"))) void uavsim_register_policies(uavsim::PolicyRegistry& registry) {
  registry.add(index_order("fixture-other-abi"));
}

#elif defined(UAVSIM_FIXTURE_NO_ENTRY)
extern "C" __attribute__((visibility("default"))) int uavsim_plugin_abi_version() { return uavsim::kPluginAbiVersion; }

#elif defined(UAVSIM_FIXTURE_NO_SYMBOLS)
// A shared library, but not a plugin.
extern "C" __attribute__((visibility("default"))) int not_a_plugin() { return 1; }

#else
#error "define one UAVSIM_FIXTURE_*"
#endif
