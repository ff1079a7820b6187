#include "uavsim/persistence/policy_file.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "uavsim/common/errors.hpp"
#include "uavsim/output/atomic_file.hpp"

namespace uavsim {

namespace {

constexpr const char* kFormat = "uavsim-policy";
constexpr const char* kStateKey = "location * 5^n + sum_i Omega_i * 5^i";

nlohmann::json layout_json(const Scenario& scenario) {
  nlohmann::json nodes = nlohmann::json::array();
  for (const NodeSpec& node : scenario.nodes) nodes.push_back({node.position_m.x(), node.position_m.y()});
  return {{"start_m", {scenario.uav.start_m.x(), scenario.uav.start_m.y()}}, {"nodes_m", nodes}, {"state_key", kStateKey}};
}

nlohmann::json table_json(const QTable& table) {
  nlohmann::json rows = nlohmann::json::array();
  table.for_each_row([&](std::uint64_t key, const double* values) {
    bool any = false;
    for (int a = 0; a < table.width(); ++a) any = any || values[a] != 0.0;
    if (!any) return;
    rows.push_back({key, std::vector<double>(values, values + table.width())});
  });
  // Rows in key order, so the same tables always give the same file.
  std::sort(rows.begin(), rows.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
    return a[0].get<std::uint64_t>() < b[0].get<std::uint64_t>();
  });
  return {{"width", table.width()}, {"rows", rows}};
}

}  // namespace

std::string policy_file_text(const Scenario& scenario, std::vector<PolicyRun>& runs) {
  nlohmann::json policies = nlohmann::json::object();
  for (PolicyRun& run : runs) {
    const auto tables = run.policy->learned_tables();
    if (tables.empty()) continue;
    nlohmann::json saved = nlohmann::json::object();
    for (const auto& [name, table] : tables) saved[name] = table_json(*table);
    policies[run.record->policy] = saved;
  }
  const nlohmann::json file = {
      {"format", kFormat}, {"version", kPolicyFileVersion}, {"layout", layout_json(scenario)}, {"policies", policies}};
  return file.dump() + "\n";
}

void save_policies(const std::string& path, const Scenario& scenario, std::vector<PolicyRun>& runs) {
  write_file_atomically(path, policy_file_text(scenario, runs));
}

void load_policies(const std::string& path, const Scenario& scenario, std::vector<PolicyRun>& runs) {
  auto fail = [&](const std::string& why) { throw InputError("--policy-in=" + path + ": " + why); };
  std::ifstream in(path);
  if (!in) fail("cannot read the file");
  nlohmann::json file;
  try {
    file = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    fail(std::string("not JSON: ") + e.what());
  }
  try {
    if (file.value("format", "") != kFormat) fail("not a uavsim policy file");
    const int version = file.value("version", 0);
    if (version != kPolicyFileVersion) {
      fail("format version " + std::to_string(version) + ", this uavsim reads version " +
           std::to_string(kPolicyFileVersion));
    }
    if (file.at("layout") != layout_json(scenario)) {
      fail("saved for another layout (the start and the node positions must be the same, in the same order)");
    }
    for (PolicyRun& run : runs) {
      const auto tables = run.policy->learned_tables();
      if (tables.empty()) continue;
      const std::string& policy = run.record->policy;
      if (!file.at("policies").contains(policy)) fail("holds no tables for policy '" + policy + "'");
      const nlohmann::json& saved = file["policies"][policy];
      for (const auto& [name, table] : tables) {
        if (!saved.contains(name)) fail("policy '" + policy + "' has no table '" + name + "'");
        const nlohmann::json& t = saved[name];
        if (t.at("width").get<int>() != table->width()) fail("table '" + name + "' has the wrong width");
        for (const nlohmann::json& row : t.at("rows")) {
          const auto key = row.at(0).get<std::uint64_t>();
          const auto values = row.at(1).get<std::vector<double>>();
          if (values.size() != static_cast<std::size_t>(table->width())) fail("a row of '" + name + "' has the wrong width");
          if (key >= table->state_count()) fail("table '" + name + "' has a key outside the state space");
          double* stored = table->values(key);
          for (std::size_t a = 0; a < values.size(); ++a) {
            if (!std::isfinite(values[a])) fail("table '" + name + "' holds a value that is not finite");
            stored[a] = values[a];
          }
        }
      }
    }
  } catch (const nlohmann::json::exception& e) {
    fail(std::string("malformed: ") + e.what());
  }
}

}  // namespace uavsim
