#pragma once
// What a run writes: summary.json, episodes.csv and trajectory.csv (--output=DIR), or a short comparison
// table on stdout. All of it is read from the run's Recorder; nothing here computes a metric of its own
// beyond means over what was recorded.

#include <filesystem>
#include <string>
#include <vector>

#include "uavsim/common/atomic_file.hpp"
#include "uavsim/run/recorder.hpp"
#include "uavsim/scenario/scenario.hpp"

namespace uavsim {

struct PolicyLoad;  // uavsim/persistence/policy_file.hpp

/// summary.json: scenario, seed and one object per policy run; with `policy_in` (what --policy-in loaded),
/// a policy_in object: the file, its version, whether it was a transfer and the settings that differ.
std::string summary_json(const Scenario& scenario, const Recorder& recorder, const PolicyLoad* policy_in = nullptr);
/// episodes.csv: one row per training episode per policy (a fleet's: per UAV too, with a `uav` column).
std::string episodes_csv(const Scenario& scenario, const Recorder& recorder);
/// episodes.csv of one UAV's run.
std::string episodes_csv(const Recorder& recorder);
/// trajectory.csv: the legs of each policy's evaluation round.
std::string trajectory_csv(const Scenario& scenario, const Recorder& recorder);
/// rounds.csv (the rounds mode): one row per round per policy.
std::string rounds_csv(const Recorder& recorder);
/// uploads.csv: a row per upload (node-to-UAV flow) of the legs trajectory.csv records: the node's own, then
/// those collected in range (policy, uav, leg, node, start_s, end_s, bytes, in_flight_bytes, los, rate_bps).
std::string uploads_csv(const Recorder& recorder);
/// The stdout table: one line per policy.
std::string comparison_table(const Scenario& scenario, const Recorder& recorder);

/// The names of the files that write_outputs writes into its directory (rounds.csv in the rounds mode).
std::vector<std::string> output_file_names(const Scenario& scenario);
/// What write_outputs writes, formatted: the files of output_file_names with their paths under `dir`, in
/// the order they are renamed into place (summary.json last).
std::vector<OutputFile> output_files(const std::filesystem::path& dir, const Scenario& scenario, const Recorder& recorder,
                                     const PolicyLoad* policy_in = nullptr);
/// Writes output_files into `dir` (created if needed) as one set (write_files_atomically): all of them or,
/// on a failure, none; `policy_in` as for summary_json.
void write_outputs(const std::filesystem::path& dir, const Scenario& scenario, const Recorder& recorder,
                   const PolicyLoad* policy_in = nullptr);

}  // namespace uavsim
