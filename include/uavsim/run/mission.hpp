#pragma once
// The runs of a scenario's policies (its RunSettings, run_settings.hpp), in order, each from the same
// initial state and each with its own generator seeded from the scenario's seed and the policy's name (so a
// policy's numbers do not depend on which other policies run with it). Used by the simulation and by the
// offline trainer alike.

#include <memory>
#include <vector>

#include "uavsim/common/rng.hpp"
#include "uavsim/run/recorder.hpp"
#include "uavsim/run/run_settings.hpp"
#include "uavsim/run/training.hpp"
#include "uavsim/run/world.hpp"

namespace uavsim {

/// One policy's run: the policy, its own generator and its record.
struct PolicyRun {
  std::unique_ptr<Rng> rng;  ///< the policy keeps a reference: it lives on the heap, where moves leave it
  std::unique_ptr<Policy> policy;  ///< built by its factory
  PolicyRecord* record = nullptr;  ///< in the Recorder given to make_policy_runs
};

/// Builds every policy of `settings` (InputError for an unknown one, SettingError for a bad option),
/// each recording into `recorder`.
std::vector<PolicyRun> make_policy_runs(const RunSettings& settings, const DecisionProblem& problem, Recorder& recorder);
/// The policies of UAV `uav` (0-based) of a fleet, on its own `problem`, without records (the fleet records):
/// UAV 1's generators are seeded as one UAV's are, UAV k's from the policy's name and "@uav-k".
std::vector<PolicyRun> make_fleet_policy_runs(const RunSettings& settings, const DecisionProblem& problem, int uav);

/// Trains each run in `training_world` and evaluates it in `evaluation_world`, in order; stops at the
/// first run the monitor interrupts (a stop requested between runs also counts), and marks it and every
/// run after it interrupted.
void run_policies(const RunSettings& settings, const DecisionProblem& problem, std::vector<PolicyRun>& runs,
                  World& training_world, World& evaluation_world, TrainingMonitor* monitor = nullptr);
/// Trains and evaluates each run in `world`.
void run_policies(const RunSettings& settings, const DecisionProblem& problem, std::vector<PolicyRun>& runs, World& world,
                  TrainingMonitor* monitor = nullptr);

}  // namespace uavsim
