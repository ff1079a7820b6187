#pragma once
// Saving and loading what learners learned, so that a policy trained offline is deployed and goes on
// learning online (--policy-out FILE, --policy-in FILE).
//
// Format (JSON, documented in docs/dynamics.md), version 2:
//
//   { "format": "uavsim-policy", "version": 2,
//     "layout": { "start_m": [x, y], "nodes_m": [[x, y], ...],
//                 "state_key": "location * 5^n + sum_i Omega_i * 5^i" },
//     "settings": { "revenue.w1": "30", "training.gamma": "0.95", "uav.speed_mps": "5", ...,
//                   "node-1.data_bytes": "0", ..., "radio.rate_bps": "250000", ... },
//     "policies": { "double-q": { "options": { "double_q.selector": "random" },
//                                 "tables": { "Q_A,Q_B": { "width": 2n, "rows": [[key, [Q_A..., Q_B...]], ...] } } },
//                   "q-learning": { "options": {}, "tables": { "Q": { "width": n, "rows": [...] } } } } }
//
// "settings" are what give the tables their meaning (policy_file_settings()); each learner's "options" are
// its own section's keys. Values are text, numbers in their shortest round-trip form, and are compared as
// text. Only rows with a non-zero value are written (a state never stored reads as zeros). Doubles are
// written with enough digits to read back exactly.
//
// Loading checks the format, the version and the layout (the same start and node positions in the same
// order; priorities may differ: they are part of the state), that the file has every table of the run's
// learners, and then the settings and the learners' options: any difference is refused, naming the key,
// unless the load is a transfer (--policy-in-transfer), which loads the tables anyway and lists the
// differences. A file of version 1 records no settings: it loads only as a transfer.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "uavsim/run/mission.hpp"
#include "uavsim/scenario/scenario.hpp"

namespace uavsim {

inline constexpr int kPolicyFileVersion = 2;  ///< the format version this uavsim writes (and reads, with 1 as a transfer)

/// The settings that give a policy file's tables their meaning in `scenario`, by key, as text: [revenue]
/// w1 w2 w3, [training] gamma and alpha, [uav] speed_mps, every rotor parameter and hover_timeout_s, each
/// node's data_bytes, generation_bps and buffer_bytes after its own overrides ("node-3.data_bytes"), and
/// what fixes the uplinks: [radio] rate_bps and latency_s, or the platform file's name and content hash
/// ("platform", "platform_fnv1a64").
std::map<std::string, std::string> policy_file_settings(const Scenario& scenario);

/// A setting whose value differs between a policy file and the run that loads it.
struct SettingDifference {
  std::string key;                   ///< "revenue.w1", "node-3.data_bytes", "double_q.selector"
  std::optional<std::string> saved;  ///< the file's value (none: the file does not have the key)
  std::optional<std::string> run;    ///< the run's value (none: the run does not have the key)
};

/// How load_policies treats settings that differ from the file's.
enum class PolicyLoadCheck {
  strict,   ///< refuse the file (InputError naming the first key that differs)
  transfer  ///< load the tables anyway and list the differences (--policy-in-transfer)
};

/// What load_policies loaded: for summary.json's policy_in.
struct PolicyLoad {
  std::string path;                ///< the file
  int version = 0;                 ///< its format version
  bool transfer = false;           ///< loaded as a transfer (PolicyLoadCheck::transfer)
  bool settings_recorded = true;   ///< false: a version-1 file, which records no settings to compare
  std::vector<SettingDifference> differences;  ///< the settings and options that differ, by key (transfer only)
};

/// The policy file's text for every run of `runs` that has learned tables.
std::string policy_file_text(const Scenario& scenario, std::vector<PolicyRun>& runs);

/// Writes policy_file_text atomically to `path`.
void save_policies(const std::string& path, const Scenario& scenario, std::vector<PolicyRun>& runs);

/// Loads into every run that has learned tables the tables saved for the same policy in `path`. Throws
/// InputError naming the file if it cannot be read, is not a uavsim policy file of a version this uavsim
/// reads, was saved for another layout, lacks a policy or a table of the run, or (unless `check` is
/// transfer) was saved under other settings or other options of a learner, or is of version 1. Nothing is
/// loaded into any run unless the whole file is accepted.
PolicyLoad load_policies(const std::string& path, const Scenario& scenario, std::vector<PolicyRun>& runs,
                         PolicyLoadCheck check = PolicyLoadCheck::strict);

}  // namespace uavsim
