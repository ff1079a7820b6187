// The uavsim command: reads the scenario and options, runs the simulation, writes the outputs.
// Exit status: 0 success, 2 bad input (one line on stderr), 1 any other failure. Nothing is written
// unless the whole run succeeded.

#include <iostream>

#include "commands.hpp"
#include "progress.hpp"
#include "uavsim/common/errors.hpp"
#include "uavsim/output/outputs.hpp"
#include "uavsim/run/monitor_chain.hpp"
#include "uavsim/scenario/scenario_reader.hpp"
#include "uavsim/sim/simulation.hpp"
#include "uavsim/version.hpp"
#include "plugins.hpp"

int main(int argc, char** argv) {
  if (const std::optional<int> status = uavsim::run_subcommand(argc, argv)) return *status;  // uavsim sweep, generate
  uavsim::Invocation invocation;
  try {
    std::vector<std::string> args(argv + 1, argv + argc);
    uavsim::cli::load_plugins(args);  // first: a plugin's policies and their option keys must be known
    invocation = uavsim::parse_command_line(args);
    const uavsim::RunOptions& options = invocation.options;
    if (options.help) {
      std::cout << uavsim::help_text();
      return 0;
    }
    if (options.version) {
      std::cout << "uavsim " << uavsim::kVersion << "\n";
      return 0;
    }
    if (options.list_policies) {
      std::cout << uavsim::policy_help_text();
      return 0;
    }
    if (!options.output_dir.empty()) uavsim::check_output_dir(options.output_dir, "--output=" + options.output_dir);

    uavsim::Simulation simulation(invocation.scenario, options.simgrid_args);
    uavsim::MonitorChain monitors;
    uavsim::TrainingProgress progress(std::cerr);
    if (uavsim::progress_wanted(options.quiet)) monitors.add(progress);
    const uavsim::Recorder recorder = simulation.run(&monitors);
    if (options.output_dir.empty()) {
      std::cout << uavsim::comparison_table(invocation.scenario, recorder);
    } else {
      uavsim::write_outputs(options.output_dir, invocation.scenario, recorder);
    }
    return 0;
  } catch (const uavsim::SettingError& e) {
    std::cerr << "uavsim: " << invocation.sources.describe(e) << "\n";
    return 2;
  } catch (const uavsim::InputError& e) {
    std::cerr << "uavsim: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "uavsim: error: " << e.what() << "\n";
    return 1;
  }
}
