// load_policy_plugin as a library function: into a registry of the caller's, all or none, and each refusal
// an InputError that names the plugin.

#include <gtest/gtest.h>

#include <string>

#include "uavsim/common/errors.hpp"
#include "uavsim/policy/plugin.hpp"

using namespace uavsim;

namespace {

std::string fixture(const std::string& name) { return std::string(UAVSIM_FIXTURE_DIR) + "/fixture-" + name + ".so"; }

PolicyInfo placeholder(std::string name) {
  return {std::move(name), "a placeholder", {}, [](const PolicyContext&) -> std::unique_ptr<Policy> { return nullptr; }};
}

std::string refusal(const std::string& path, PolicyRegistry& registry) {
  try {
    load_policy_plugin(path, registry);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(loaded)";
}

}  // namespace

TEST(PluginLoader, RegistersIntoTheGivenRegistryOnce) {
  PolicyRegistry registry;
  load_policy_plugin(fixture("good"), registry);
  load_policy_plugin(fixture("good"), registry);  // the same file again: nothing happens
  ASSERT_NE(registry.find("fixture-index"), nullptr);
  EXPECT_EQ(registry.names(), "fixture-index");
  EXPECT_EQ(PolicyRegistry::global().find("fixture-index"), nullptr);

  // The policy works: descending index order by default.
  DecisionProblem::Config config;
  for (int i = 0; i < 3; ++i) config.nodes.push_back(NodeSite{{10.0 * i, 0.0}, 1, 0.0});
  const DecisionProblem problem(config);
  const LearningParams learning;
  const PolicyOptions options("fixture_index", {{"order", "descending"}});
  Rng rng(1);
  auto policy = registry.at("fixture-index").make(PolicyContext{problem, learning, options, rng});
  EXPECT_EQ(policy->choose(problem.initial_state()), 2);
}

TEST(PluginLoader, AClashRegistersNothing) {
  PolicyRegistry registry;
  registry.add(placeholder("greedy"));
  const std::string path = fixture("clash");
  EXPECT_EQ(refusal(path, registry), "plugin '" + path + "': policy 'greedy' is already registered");
  EXPECT_EQ(registry.find("fixture-before-clash"), nullptr);
  EXPECT_EQ(registry.names(), "greedy");
}

TEST(PluginLoader, EachRefusalNamesThePlugin) {
  for (const std::string name : {"no-symbols", "no-entry", "other-abi", "bad-name", "empty", "missing"}) {
    PolicyRegistry registry;
    const std::string path = fixture(name);
    const std::string message = refusal(path, registry);
    EXPECT_EQ(message.rfind("plugin '" + path + "': ", 0), 0u) << message;
    EXPECT_TRUE(registry.all().empty()) << name;
  }
}

TEST(PluginLoader, TheAbiIsMajorAndMinor) {
  EXPECT_EQ(kPluginAbiVersion, kVersionMajor * 1000 + kVersionMinor);
  const std::string message = refusal(fixture("other-abi"), PolicyRegistry::global());
  EXPECT_NE(message.find("built for uavsim 0.999, this is uavsim " + std::string(kVersion)), std::string::npos) << message;
}
