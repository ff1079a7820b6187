#pragma once
// The results of a sweep's runs in two files:
//   runs.csv     one row per run and policy: the combination's settings, the seed, and the evaluation's
//                numbers from the run's summary.json
//   summary.csv  one row per combination, policy and metric: n, mean, standard deviation and the 95%
//                Student-t confidence interval across the seeds
// docs/studies.md lists the columns.

#include <string>
#include <vector>

#include "study/sweep.hpp"

namespace uavsim {

/// One policy's evaluation in one run.
struct GatheredRow {
  const SweepRun* run = nullptr;
  std::string policy;
  long long episodes = 0;
  bool mission = false;         ///< from a rounds-mode run: its mission_totals, not an evaluation
  std::string order;            ///< 1-based nodes in service order, space-separated
  std::vector<double> metrics;  ///< in gathered_metrics() order; NaN where the run has no value
};

/// The metric columns: revenue, discounted_return, energy_j, distance_m, duration_s, mean_delay_s (over the
/// served nodes), mean_delay_s_p1 .. mean_delay_s_p4 (per priority class; NaN if the class is absent);
/// then the rounds mode's served, failures, battery_swaps, collected_bytes, lost_bytes, nodes_alive and
/// mean_age_of_information_s (NaN for a run in the episodes mode).
const std::vector<std::string>& gathered_metrics();

/// Reads every run's summary.json, in run order. Throws std::runtime_error naming a file it cannot read.
std::vector<GatheredRow> gather_runs(const std::vector<SweepRun>& runs);

std::string runs_csv(const SweepSpec& spec, const std::vector<GatheredRow>& rows);
std::string summary_csv(const SweepSpec& spec, const std::vector<GatheredRow>& rows);
/// A short table for the terminal: per combination and policy, n, revenue and energy with their 95% CI.
std::string summary_table(const std::vector<GatheredRow>& rows);

/// Writes runs.csv and summary.csv into the sweep's directory, each atomically.
void write_gathered(const SweepSpec& spec, const std::vector<GatheredRow>& rows);

}  // namespace uavsim
