// The uavsim command: reads the scenario and options, runs the simulation, writes the outputs.
// Exit status: 0 success, 2 bad input (one line on stderr), 1 any other failure, 130 / 143 stopped by
// SIGINT / SIGTERM (the outputs then hold what completed and say interrupted). Nothing is written unless
// the run succeeded or was stopped cleanly.

#include <iostream>
#include <optional>

#include "commands.hpp"
#include "progress.hpp"
#include "uavsim/common/errors.hpp"
#include "uavsim/common/text.hpp"
#include "uavsim/output/outputs.hpp"
#include "uavsim/policy/plugin.hpp"
#include "uavsim/run/monitor_chain.hpp"
#include "uavsim/scenario/scenario_reader.hpp"
#include "uavsim/sim/command_run.hpp"
#include "uavsim/version.hpp"
#include "plugins.hpp"
#include "replay_page.hpp"
#include "interrupt.hpp"

namespace {

/// A node given more data_bytes than its buffer_bytes holds the buffer's worth and loses the rest at the start
/// (counted in its lost_bytes; docs/dynamics.md says why this is not refused): said once, on stderr.
void note_data_over_buffer(const uavsim::Scenario& scenario) {
  std::string nodes;
  int count = 0;
  double lost_bytes = 0.0;
  for (int i = 0; i < static_cast<int>(scenario.nodes.size()); ++i) {
    const uavsim::NodeDataParams data = uavsim::node_params(scenario, i).data;
    if (!(data.initial_bytes > data.buffer_bytes)) continue;
    lost_bytes += data.initial_bytes - data.buffer_bytes;
    if (++count <= 3) {
      nodes += (count == 1 ? "" : ", ") + std::string("node-") + std::to_string(i + 1) + " " +
               uavsim::shortest_text(data.initial_bytes) + " > " + uavsim::shortest_text(data.buffer_bytes);
    }
  }
  if (count == 0) return;
  std::cerr << "uavsim: " << count << (count == 1 ? " node has" : " nodes have") << " data_bytes over buffer_bytes ("
            << nodes << (count > 3 ? ", ..." : "") << "): " << uavsim::shortest_text(lost_bytes)
            << " bytes are lost at the start (counted as lost)\n";
}

}  // namespace

int main(int argc, char** argv) {
  // `plugin = PATH.so` lines of scenario files load like --plugin (for sweeps' checks too).
  uavsim::set_scenario_plugin_loader([](const std::string& path) { uavsim::load_policy_plugin(path); });
  if (const std::optional<int> status = uavsim::run_subcommand(argc, argv)) return *status;  // uavsim sweep, generate, train, view
  uavsim::Invocation invocation;
  try {
    std::vector<std::string> args(argv + 1, argv + argc);
    uavsim::cli::load_plugins(args);  // first: a plugin's policies and their option keys must be known
    // --view: the replay page of the outputs, DIR/replay.html (uavsim view; docs/view.md).
    const bool view = std::erase(args, std::string("--view")) > 0;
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
    if (view && options.output_dir.empty()) throw uavsim::InputError("command line: --view needs --output=DIR");
    uavsim::CommandRun run(invocation);
    if (!options.quiet) note_data_over_buffer(invocation.scenario);
    // A transfer is the user's choice, but a table on stdout would not show it: say what differs.
    const uavsim::PolicyLoad* policy_in = run.policy_in();
    if (policy_in != nullptr && !options.quiet && (!policy_in->settings_recorded || !policy_in->differences.empty())) {
      std::string what = policy_in->settings_recorded ? "saved under other settings: " : "format version 1 records no settings";
      for (std::size_t i = 0; i < policy_in->differences.size(); ++i) {
        what += (i == 0 ? "" : ", ") + policy_in->differences[i].key;
      }
      std::cerr << "uavsim: --policy-in=" << options.policy_in << " loaded as a transfer (" << what << ")\n";
    }
    uavsim::MonitorChain monitors;
    uavsim::TrainingProgress progress(std::cerr);
    if (uavsim::progress_wanted(options.quiet)) monitors.add(progress);
    uavsim::InterruptMonitor interrupt;  // after the engine, whose own SIGINT handler would exit at once
    monitors.add(interrupt);
    const uavsim::Recorder& recorder = run.run(&monitors);  // not a copy: a long training's records are large
    if (options.output_dir.empty()) std::cout << uavsim::comparison_table(invocation.scenario, recorder);
    run.write_outputs();
    // The replay page reads the outputs just written (uavsim view).
    if (view && !options.output_dir.empty()) {
      uavsim::write_replay_page(options.output_dir, std::filesystem::path(options.output_dir) / "replay.html");
    }
    return uavsim::InterruptMonitor::exit_status();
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
