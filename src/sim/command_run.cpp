#include "uavsim/sim/command_run.hpp"

#include <stdexcept>

#include "uavsim/common/atomic_file.hpp"
#include "uavsim/output/outputs.hpp"

namespace uavsim {

CommandRun::CommandRun(const Invocation& invocation) : invocation_(invocation) {
  const RunOptions& options = invocation.options;
  const Scenario& scenario = invocation.scenario;
  if (!options.output_dir.empty()) {
    check_output_dir(options.output_dir, "--output=" + options.output_dir, output_file_names(scenario));
  }
  if (!options.policy_out.empty()) check_output_file(options.policy_out, "--policy-out=" + options.policy_out);
  simulation_ = std::make_unique<Simulation>(scenario, options.simgrid_args);
  if (!options.policy_in.empty()) {
    policy_in_ = load_policies(options.policy_in, scenario, simulation_->policy_runs(),
                               options.policy_in_transfer ? PolicyLoadCheck::transfer : PolicyLoadCheck::strict);
  }
}

const Recorder& CommandRun::run(TrainingMonitor* monitor) {
  recorder_ = &simulation_->run(monitor);
  return *recorder_;
}

void CommandRun::write_outputs() {
  if (recorder_ == nullptr) throw std::logic_error("CommandRun::write_outputs before run()");
  const RunOptions& options = invocation_.options;
  std::vector<OutputFile> files;
  if (!options.output_dir.empty()) files = output_files(options.output_dir, invocation_.scenario, *recorder_, policy_in());
  if (!options.policy_out.empty()) {
    files.push_back({options.policy_out, policy_file_text(invocation_.scenario, simulation_->policy_runs())});
  }
  write_files_atomically(files);
}

}  // namespace uavsim
