#pragma once
// The run of one uavsim invocation, from its read arguments to its written files: what the uavsim command
// does (src/cli/main.cpp) and what the Python module's run() does (python/bindings.cpp), written once so
// that the two cannot drift apart. Its steps are separate calls because each caller adds its own between
// them: the command installs its SIGINT monitor once SimGrid's engine exists, and notes a --policy-in
// transfer on stderr; Python releases its lock around the run.
//
//   CommandRun run(invocation);   // outputs checked, the Simulation built, --policy-in loaded
//   run.run(monitor);             // the simulation
//   run.write_outputs();          // --output and --policy-out, as one set

#include <memory>
#include <optional>

#include "uavsim/persistence/policy_file.hpp"
#include "uavsim/run/recorder.hpp"
#include "uavsim/scenario/scenario_reader.hpp"
#include "uavsim/sim/simulation.hpp"

namespace uavsim {

/// One invocation's run. InputError or SettingError on bad input, always before anything is written.
/// --help, --version, --policy=help and the comparison table (printed without --output) are the caller's.
class CommandRun {
 public:
  /// Checks that the invocation's outputs can be written (--output, --policy-out) before any work, builds
  /// its Simulation (SimGrid's engine: one per process) and loads --policy-in into its policies.
  explicit CommandRun(const Invocation& invocation);

  /// What --policy-in loaded (null: not given).
  const PolicyLoad* policy_in() const { return policy_in_ ? &*policy_in_ : nullptr; }
  /// Runs the simulation; `monitor` is told of training progress and may stop it (null: none).
  const Recorder& run(TrainingMonitor* monitor = nullptr);
  /// The records of run().
  const Recorder& recorder() const { return *recorder_; }
  /// Writes the outputs (--output) and --policy-out after run(), as one set (write_files_atomically: a
  /// full disk leaves none of them).
  void write_outputs();

 private:
  const Invocation& invocation_;
  std::unique_ptr<Simulation> simulation_;
  std::optional<PolicyLoad> policy_in_;
  const Recorder* recorder_ = nullptr;
};

}  // namespace uavsim
