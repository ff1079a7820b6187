// The uavsim command line: its run options, the scenario file it names and the plugins that file names,
// and the texts of --help and --policy=help. The command line's reader of a Scenario, beside the file's
// (scenario_reader.hpp declares both): library users, the sweep's check of its runs (uavsim_study) and the
// fuzz build (no uavsim_cli) parse command lines too.

#include <boost/program_options.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "scenario/reading.hpp"
#include "scenario/settings_schema.hpp"
#include "uavsim/scenario/scenario_reader.hpp"

namespace uavsim {

namespace po = boost::program_options;
using reader::index_lines;
using reader::key_options;
using reader::kCommandLineStyle;
using reader::LineIndex;
using reader::load_named_plugins;
using reader::parse_overrides;
using reader::plugin_loader;
using reader::policy_keys;
using reader::read;
using reader::Setting;
using reader::settings;
using reader::store_command_line;

namespace {

po::options_description run_options() {
  po::options_description run("Run options");
  run.add_options()("output", po::value<std::string>(), "write summary.json, episodes.csv and trajectory.csv into DIR")(
      "policy-in", po::value<std::string>(), "load the learners' tables from FILE before the run")(
      "policy-in-transfer", "with --policy-in: load the tables even if saved under other settings")(
      "policy-out", po::value<std::string>(), "save the learners' tables to FILE after the run")(
      "quiet", "no progress or informational messages")("help", "this help")("version", "print the version")(
      "scenario", po::value<std::string>(), "scenario file (positional)");
  return run;
}

/// Loads the plugins the command line's scenario file names, before the command line is parsed for real:
/// their policies' keys may be given as options too. Anything wrong here is left for that parse to report.
void preload_scenario_plugins(const std::vector<std::string>& args) {
  std::string path;
  try {
    po::options_description all;
    all.add(run_options()).add(key_options());
    po::positional_options_description positional;
    positional.add("scenario", 1);
    const po::parsed_options parsed = po::command_line_parser(args)
                                          .options(all)
                                          .positional(positional)
                                          .style(kCommandLineStyle)
                                          .allow_unregistered()
                                          .run();
    for (const po::option& o : parsed.options) {
      if (o.string_key == "scenario" && !o.value.empty()) path = o.value.front();
    }
  } catch (const po::error&) {
    return;
  }
  std::ifstream file(path);
  if (path.empty() || !file) return;
  std::ostringstream text;
  text << file.rdbuf();
  LineIndex index;
  try {
    index = index_lines(text.str(), path);
  } catch (const InputError&) {
    return;
  }
  const std::string base_dir = std::filesystem::path(path).parent_path().string();
  load_named_plugins(index, path, base_dir.empty() ? "." : base_dir);
}

}  // namespace

Invocation parse_command_line(const std::vector<std::string>& args) {
  Invocation invocation;
  std::vector<std::string> ours;
  for (const std::string& arg : args) {
    if (arg.rfind("--cfg=", 0) == 0 || arg.rfind("--log=", 0) == 0) {
      invocation.options.simgrid_args.push_back(arg);
    } else {
      ours.push_back(arg);
    }
  }

  if (plugin_loader()) preload_scenario_plugins(ours);
  po::options_description all;
  all.add(run_options()).add(key_options());
  po::positional_options_description positional;
  positional.add("scenario", 1);
  const po::parsed_options cli = parse_overrides(ours, all, &positional);

  po::variables_map vm;
  store_command_line(cli, vm);
  RunOptions& options = invocation.options;
  options.help = vm.count("help") > 0;
  options.version = vm.count("version") > 0;
  options.quiet = vm.count("quiet") > 0;
  options.list_policies = vm.count("policy") && vm["policy"].as<std::string>() == "help";
  if (vm.count("output")) {
    options.output_dir = vm["output"].as<std::string>();
    if (options.output_dir.empty()) throw InputError("command line: --output needs a directory");
  }
  for (const auto& [name, target] : {std::pair{"policy-in", &options.policy_in}, std::pair{"policy-out", &options.policy_out}}) {
    if (!vm.count(name)) continue;
    *target = vm[name].as<std::string>();
    if (target->empty()) throw InputError(std::string("command line: --") + name + " needs a file");
  }
  options.policy_in_transfer = vm.count("policy-in-transfer") > 0;
  if (options.help || options.version || options.list_policies) return invocation;
  if (options.policy_in_transfer && options.policy_in.empty()) {
    throw InputError("command line: --policy-in-transfer needs --policy-in=FILE");
  }

  if (vm.count("scenario")) {
    const std::string path = vm["scenario"].as<std::string>();
    std::ifstream file(path);
    if (!file) throw InputError("cannot read scenario file '" + path + "'");
    std::ostringstream text;
    text << file.rdbuf();
    if (file.bad()) throw InputError("cannot read scenario file '" + path + "'");
    const std::string base_dir = std::filesystem::path(path).parent_path().string();
    invocation.scenario = read(text.str(), path, base_dir.empty() ? "." : base_dir, &cli, invocation.sources);
  } else {
    invocation.scenario = read(default_scenario_text(), "embedded paper-scenario1.ini", "", &cli, invocation.sources);
  }
  // A policy file holds one UAV's tables (here, so that the command and the Python module both refuse it).
  const int uavs = invocation.scenario.fleet.uavs;
  if (uavs > 1 && (!options.policy_in.empty() || !options.policy_out.empty())) {
    throw InputError(std::string("command line: ") + (options.policy_in.empty() ? "--policy-out" : "--policy-in") +
                     " holds one UAV's tables, and fleet.uavs = " + std::to_string(uavs) + " gives every UAV its own");
  }
  return invocation;
}

std::string help_text() {
  std::ostringstream out;
  out << "usage: uavsim [SCENARIO.ini] [--key=value ...] [--output=DIR] [--cfg=simgrid/option:value ...]\n"
         "       uavsim sweep ...     runs of many settings and seeds (uavsim sweep --help)\n"
         "       uavsim generate ...  a random scenario file (uavsim generate --help)\n"
         "       uavsim train ...     train ddqn's network over random layouts (uavsim train --help)\n"
         "       uavsim view DIR      a replay of a run's outputs in one HTML page (uavsim view --help)\n\n"
         "Simulates a UAV base station that collects data from IoT nodes with service priorities, choosing\n"
         "the next node with a policy (--policy=help lists them). Without SCENARIO, runs the embedded paper\n"
         "scenario 1 with greedy and double-q. Every scenario key is also an option: --section.key=value.\n\n"
         "Run options:\n"
         "  --output=DIR      write summary.json, episodes.csv and trajectory.csv (and rounds.csv) into DIR\n"
         "  --policy-in=FILE  load the learners' tables (saved by --policy-out) before the run; the file must\n"
         "                    have been saved under the same settings (weights, gamma, speed, ...)\n"
         "  --policy-in-transfer\n"
         "                    with --policy-in: load a file saved under other settings too, listing them in\n"
         "                    summary.json (policy_in)\n"
         "  --policy-out=FILE save the learners' tables after the run (docs/dynamics.md: the format)\n"
         "  --view            with --output: also write DIR/replay.html, the run's replay (uavsim view)\n"
         "  --quiet           no progress or informational messages\n"
         "  --plugin=PATH.so  load the policies of a plugin (repeatable; docs/module.md)\n"
         "  --cfg=NAME:VALUE  a SimGrid configuration (for example --cfg=network/model:LV08)\n"
         "  --log=SPEC        a SimGrid log setting (for example --log=uavsim.thres:verbose)\n"
         "  --help, --version\n\n"
         "Scenario keys (default in brackets):\n";
  const Scenario defaults;
  std::string section;
  // A key's [section] heading, when it starts a new one (the policies' keys have sections of their own).
  auto heading = [&out, &section](const std::string& key) {
    const auto dot = key.find('.');
    const std::string this_section = dot == std::string::npos ? "" : key.substr(0, dot);
    if (this_section != section) {
      section = this_section;
      out << "  [" << section << "]\n";
    }
  };
  for (const Setting& s : settings()) {
    heading(s.key);
    const std::string value = s.show(defaults);
    out << "    " << s.key << (value.empty() ? "" : " [" + value + "]") << "\n        " << s.help << "\n";
  }
  for (const auto& [key, option] : policy_keys()) {
    heading(key);
    out << "    " << key << " [" << option->default_value << "]\n        " << option->help << "\n";
  }
  return out.str();
}

std::string policy_help_text() {
  std::ostringstream out;
  for (const PolicyInfo* info : PolicyRegistry::global().all()) {
    out << info->name << "\n    " << info->summary << "\n";
    for (const PolicyOption& option : info->options) {
      out << "    [" << PolicyRegistry::section_of(info->name) << "] " << option.key << " = " << option.default_value
          << " (the default)\n        " << option.help << "\n";
    }
  }
  return out.str();
}

}  // namespace uavsim
