#pragma once
// Saving and loading what learners learned, so that a policy trained offline is deployed and goes on
// learning online (--policy-out FILE, --policy-in FILE).
//
// Format (JSON, documented in docs/dynamics.md):
//
//   { "format": "uavsim-policy", "version": 1,
//     "layout": { "start_m": [x, y], "nodes_m": [[x, y], ...],
//                 "state_key": "location * 5^n + sum_i Omega_i * 5^i" },
//     "policies": { "q-learning": { "Q": { "width": n, "rows": [[key, [q_1, ..., q_n]], ...] } },
//                   "double-q": { "Q_A,Q_B": { "width": 2n, "rows": [[key, [Q_A..., Q_B...]], ...] } } } }
//
// Only rows with a non-zero value are written (a state never stored reads as zeros). Doubles are written
// with enough digits to read back exactly. Loading checks the format, the version and the layout: the same
// start and the same node positions in the same order (priorities may differ: they are part of the state).

#include <string>
#include <vector>

#include "uavsim/run/mission.hpp"
#include "uavsim/scenario/scenario.hpp"

namespace uavsim {

inline constexpr int kPolicyFileVersion = 1;  ///< the format version this uavsim writes and reads

/// The policy file's text for every run of `runs` that has learned tables.
std::string policy_file_text(const Scenario& scenario, std::vector<PolicyRun>& runs);

/// Writes policy_file_text atomically to `path`.
void save_policies(const std::string& path, const Scenario& scenario, std::vector<PolicyRun>& runs);

/// Loads into every run that has learned tables the tables saved for the same policy in `path`. Throws
/// InputError naming the file if it cannot be read, is not a uavsim policy file of this version, was saved
/// for another layout, or lacks a policy or a table of the run.
void load_policies(const std::string& path, const Scenario& scenario, std::vector<PolicyRun>& runs);

}  // namespace uavsim
