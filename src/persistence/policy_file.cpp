#include "uavsim/persistence/policy_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "uavsim/common/atomic_file.hpp"
#include "uavsim/common/content_hash.hpp"
#include "uavsim/common/errors.hpp"
#include "uavsim/common/text.hpp"

namespace uavsim {

namespace {

constexpr const char* kFormat = "uavsim-policy";
constexpr const char* kStateKey = "location * 5^n + sum_i Omega_i * 5^i";

using TextMap = std::map<std::string, std::string>;

nlohmann::json layout_json(const Scenario& scenario) {
  nlohmann::json nodes = nlohmann::json::array();
  for (const NodeSpec& node : scenario.nodes) nodes.push_back({node.position_m.x(), node.position_m.y()});
  return {{"start_m", {scenario.uav.start_m.x(), scenario.uav.start_m.y()}}, {"nodes_m", nodes}, {"state_key", kStateKey}};
}

nlohmann::json table_json(const LearnedTable& table) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& [key, values] : table.rows) rows.push_back({key, values});  // in key order: the same file
  return {{"width", table.width}, {"rows", rows}};
}

/// An option's value as compared: a number in its shortest form ("0.50" and "0.5" are one value), any
/// other text as it is.
std::string option_text(const std::string& text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [stop, ec] = std::from_chars(text.data(), end, value);
  if (!text.empty() && ec == std::errc() && stop == end && std::isfinite(value)) return shortest_text(value);
  return text;
}

/// A learner's own section, "double_q.selector" -> its value in `scenario` (the default where unset).
TextMap learner_options(const Scenario& scenario, const std::string& policy) {
  TextMap out;
  const PolicyInfo* info = PolicyRegistry::global().find(policy);
  if (info == nullptr) return out;
  const std::string section = PolicyRegistry::section_of(policy);
  const auto options = scenario.policy_options.find(section);
  for (const PolicyOption& option : info->options) {
    const std::string& text =
        options == scenario.policy_options.end() ? option.default_value : options->second.text(option.key);
    out[section + "." + option.key] = option_text(text);
  }
  return out;
}

/// Adds to `out` every key whose value differs between `saved` and `run`, or that only one of them has.
void add_differences(const TextMap& saved, const TextMap& run, std::vector<SettingDifference>& out) {
  std::set<std::string> keys;
  for (const auto& [key, value] : saved) keys.insert(key);
  for (const auto& [key, value] : run) keys.insert(key);
  for (const std::string& key : keys) {
    const auto s = saved.find(key);
    const auto r = run.find(key);
    std::optional<std::string> saved_value, run_value;
    if (s != saved.end()) saved_value = s->second;
    if (r != run.end()) run_value = r->second;
    if (saved_value != run_value) out.push_back({key, saved_value, run_value});
  }
}

/// "revenue.w1 = 30", or "no revenue.w1".
std::string said(const std::string& key, const std::optional<std::string>& value) {
  return value ? key + " = " + *value : "no " + key;
}

/// A file whose JSON is well-formed but not what a policy file holds where it says `what`.
struct Malformed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A JSON object of texts (the file's "settings" or a learner's "options").
TextMap text_map(const nlohmann::json& object, const std::string& what) {
  if (!object.is_object()) throw Malformed(what + " is not an object");
  TextMap out;
  for (const auto& [key, value] : object.items()) {
    if (!value.is_string()) throw Malformed(what + ": '" + key + "' is not text");
    out[key] = value.get<std::string>();
  }
  return out;
}

/// A run's tables as read, before anything is loaded into its policy.
struct StagedTables {
  Policy* policy = nullptr;
  std::vector<LearnedTable> tables;
};

}  // namespace

std::map<std::string, std::string> policy_file_settings(const Scenario& scenario) {
  TextMap out;
  auto put = [&out](const std::string& key, double value) { out[key] = shortest_text(value); };
  put("revenue.w1", scenario.revenue.w1);
  put("revenue.w2", scenario.revenue.w2);
  put("revenue.w3", scenario.revenue.w3);
  put("training.gamma", scenario.training.learning.gamma);
  put("training.alpha", scenario.training.learning.alpha);
  const Scenario::Uav& uav = scenario.uav;
  put("uav.speed_mps", uav.speed_mps);
  put("uav.blade_profile_power_w", uav.rotor.blade_profile_power_w);
  put("uav.induced_power_w", uav.rotor.induced_power_w);
  put("uav.tip_speed_mps", uav.rotor.tip_speed_mps);
  put("uav.mean_induced_velocity_mps", uav.rotor.mean_induced_velocity_mps);
  put("uav.fuselage_drag_ratio", uav.rotor.fuselage_drag_ratio);
  put("uav.air_density_kgpm3", uav.rotor.air_density_kgpm3);
  put("uav.rotor_solidity", uav.rotor.rotor_solidity);
  put("uav.rotor_disc_area_m2", uav.rotor.rotor_disc_area_m2);
  put("uav.hover_timeout_s", uav.hover_timeout_s);
  // What fixes the service times: each node's data (its own overrides applied) and its uplink.
  for (std::size_t i = 0; i < scenario.nodes.size(); ++i) {
    const NodeParams params = node_params(scenario, static_cast<int>(i));
    const std::string node = "node-" + std::to_string(i + 1) + ".";
    put(node + "data_bytes", params.data.initial_bytes);
    put(node + "generation_bps", params.data.generation_bps);
    put(node + "buffer_bytes", params.data.buffer_bytes);
  }
  if (scenario.platform_file.empty()) {
    put("radio.rate_bps", scenario.radio.rate_bps);
    put("radio.latency_s", scenario.radio.latency_s);
    // The a2g channel and the shared medium fix the rates too; recorded only when in use, so that files
    // saved under the paper's fixed links read as they always did.
    if (scenario.radio.model == RadioModel::a2g || scenario.radio.range_m > 0.0) {
      const A2gParams& a = scenario.radio.a2g;
      out["radio.model"] = scenario.radio.model == RadioModel::a2g ? "a2g" : "fixed";
      out["radio.environment"] = a2g_environment_name(a.environment);
      put("radio.frequency_hz", a.frequency_hz);
      put("radio.bandwidth_hz", a.bandwidth_hz);
      put("radio.tx_power_dbm", a.tx_power_dbm);
      put("radio.noise_dbm_per_hz", a.noise_dbm_per_hz);
      put("radio.range_m", scenario.radio.range_m);
      put("uav.altitude_m", scenario.altitude_m());
    }
  } else {
    // The file's name, not its path (a policy trained on one machine is deployed on another), and its
    // content, which is what gives the routes their rates.
    out["platform"] = std::filesystem::path(scenario.platform_file).filename().string();
    std::ifstream in(scenario.platform_file, std::ios::binary);
    std::ostringstream content;
    content << in.rdbuf();
    out["platform_fnv1a64"] = in ? fnv1a64_hex(content.str()) : "unreadable";
  }
  return out;
}

std::string policy_file_text(const Scenario& scenario, std::vector<PolicyRun>& runs) {
  nlohmann::json policies = nlohmann::json::object();
  for (PolicyRun& run : runs) {
    const std::vector<LearnedTable> tables = run.policy->learned();
    if (tables.empty()) continue;
    nlohmann::json saved = nlohmann::json::object();
    for (const LearnedTable& table : tables) saved[table.name] = table_json(table);
    policies[run.record->policy] = {{"options", learner_options(scenario, run.record->policy)}, {"tables", saved}};
  }
  const nlohmann::json file = {{"format", kFormat},
                               {"version", kPolicyFileVersion},
                               {"layout", layout_json(scenario)},
                               {"settings", policy_file_settings(scenario)},
                               {"policies", policies}};
  return file.dump() + "\n";
}

void save_policies(const std::string& path, const Scenario& scenario, std::vector<PolicyRun>& runs) {
  write_file_atomically(path, policy_file_text(scenario, runs));
}

PolicyLoad load_policies(const std::string& path, const Scenario& scenario, std::vector<PolicyRun>& runs,
                         PolicyLoadCheck check) {
  auto fail = [&](const std::string& why) { throw InputError("--policy-in=" + path + ": " + why); };
  std::ifstream in(path);
  if (!in) fail("cannot read the file");
  nlohmann::json file;
  try {
    file = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    fail(std::string("not JSON: ") + e.what());
  }
  PolicyLoad load;
  load.path = path;
  load.transfer = check == PolicyLoadCheck::transfer;
  std::vector<StagedTables> staged;
  try {
    if (!file.is_object() || file.value("format", "") != kFormat) fail("not a uavsim policy file");
    load.version = file.value("version", 0);
    if (load.version != kPolicyFileVersion && load.version != 1) {
      fail("format version " + std::to_string(load.version) + ", this uavsim reads version " +
           std::to_string(kPolicyFileVersion));
    }
    if (load.version == 1 && !load.transfer) {
      fail("format version 1 predates the settings check: it does not record the weights, gamma, speed, rotor, "
           "service times or learner options its tables were learned under; --policy-in-transfer loads it anyway");
    }
    if (file.at("layout") != layout_json(scenario)) {
      fail("saved for another layout (the start and the node positions must be the same, in the same order)");
    }
    load.settings_recorded = load.version >= 2;
    if (load.settings_recorded) {
      add_differences(text_map(file.at("settings"), "settings"), policy_file_settings(scenario), load.differences);
    }
    std::set<std::string> compared;  // a learner's options, once however many of its runs there are
    for (PolicyRun& run : runs) {
      std::vector<LearnedTable> tables = run.policy->learned();
      if (tables.empty()) continue;
      const std::string& policy = run.record->policy;
      if (!file.at("policies").contains(policy)) fail("holds no tables for policy '" + policy + "'");
      const nlohmann::json& entry = file["policies"][policy];
      // Version 1 kept the tables right under the policy's name, and no options.
      const nlohmann::json& saved = load.version == 1 ? entry : entry.at("tables");
      if (load.settings_recorded && compared.insert(policy).second) {
        add_differences(text_map(entry.at("options"), "policy '" + policy + "' options"),
                        learner_options(scenario, policy), load.differences);
      }
      for (LearnedTable& table : tables) {
        const std::string& name = table.name;
        if (!saved.contains(name)) fail("policy '" + policy + "' has no table '" + name + "'");
        const nlohmann::json& t = saved[name];
        if (t.at("width").get<int>() != table.width) fail("table '" + name + "' has the wrong width");
        table.rows.clear();  // the policy's own rows: the file's replace them
        for (const nlohmann::json& row : t.at("rows")) {
          const auto key = row.at(0).get<std::uint64_t>();
          auto values = row.at(1).get<std::vector<double>>();
          if (values.size() != static_cast<std::size_t>(table.width)) fail("a row of '" + name + "' has the wrong width");
          if (key >= table.key_limit) fail("table '" + name + "' has a key outside the state space");
          for (double v : values) {
            if (!std::isfinite(v)) fail("table '" + name + "' holds a value that is not finite");
          }
          table.rows.emplace_back(key, std::move(values));
        }
      }
      staged.push_back({run.policy.get(), std::move(tables)});
    }
  } catch (const nlohmann::json::exception& e) {
    fail(std::string("malformed: ") + e.what());
  } catch (const Malformed& e) {
    fail(std::string("malformed: ") + e.what());
  }
  std::sort(load.differences.begin(), load.differences.end(),
            [](const SettingDifference& a, const SettingDifference& b) { return a.key < b.key; });
  if (!load.differences.empty() && !load.transfer) {
    const SettingDifference& d = load.differences.front();
    const std::size_t more = load.differences.size() - 1;
    fail("saved with " + said(d.key, d.saved) + ", this run has " + said(d.key, d.run) +
         (more == 0 ? "" : " (and " + std::to_string(more) + (more == 1 ? " more setting differs)" : " more settings differ)")) +
         "; --policy-in-transfer loads it anyway");
  }
  // Everything is accepted: only now are the runs' tables written.
  for (const StagedTables& t : staged) t.policy->load_learned(t.tables);
  return load;
}

}  // namespace uavsim
