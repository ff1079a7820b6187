// Scenario files are INI files read by Boost.Program_options, which knows the grammar, the sections, the
// unknown keys and the keys given twice, but not line numbers. A light index of the file's lines (the same
// grammar: '#' comments, [section], key = value) lets every error name its line. The keys and their checks
// are the settings schema's (settings_schema.hpp); the uavsim command line is parsed in
// src/scenario/command_line.cpp, over the same reading.

#include "uavsim/scenario/scenario_reader.hpp"

#include <boost/program_options.hpp>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "common/program_options_message.hpp"
#include "default_scenario.hpp"
#include "scenario/reading.hpp"
#include "scenario/settings_schema.hpp"
#include "scenario/values.hpp"
#include "uavsim/common/text.hpp"

namespace uavsim {

namespace po = boost::program_options;

namespace reader {

namespace {

/// A path a scenario file names, relative to its folder unless absolute.
std::string relative_to(const std::string& base_dir, const std::string& path) {
  if (base_dir.empty() || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(base_dir) / path).string();
}

/// The random channel's keys need the a2g channel's SNR, and the model does not yet cover them with the
/// shared medium: the first key set names itself.
void check_random_channel(const Scenario& s) {
  const ChannelRandomness& r = s.radio.randomness;
  if (!r.any()) return;
  std::string key = "radio.los", value = "random";
  if (r.los != LosDraw::random) {
    if (r.shadowing_db > 0.0) {
      key = "radio.shadowing_db";
      value = shortest_text(r.shadowing_db);
    } else {
      key = "radio.fading";
      value = r.fading == Fading::rayleigh ? "rayleigh" : "rician";
    }
  }
  if (s.radio.model != RadioModel::a2g) {
    throw SettingError(key, value, "needs radio.model = a2g (the fixed model has no path loss or SNR to draw)");
  }
  if (s.radio.range_m > 0.0) {
    throw SettingError(key, value,
                       "the random channel does not combine with the shared medium (radio.range_m > 0) yet: its "
                       "hovers are predicted for the mean channel");
  }
}

/// The settings of [fleet], [radio] and [uav] altitude_m that are fine alone but not together: each refusal
/// names the key to change.
void check_fleet_and_radio(const Scenario& s) {
  const Scenario::Fleet& fleet = s.fleet;
  const std::string uavs = std::to_string(fleet.uavs);
  if (!fleet.bases.empty() && static_cast<int>(fleet.bases.size()) != fleet.uavs) {
    throw SettingError("fleet.base", shortest_text(fleet.bases.front().x()) + " " + shortest_text(fleet.bases.front().y()),
                       "given " + std::to_string(fleet.bases.size()) + " times for fleet.uavs = " + uavs +
                           ": one per UAV, or none (every UAV at uav.start_m)");
  }
  // A start or a base so far out that its distance to a node overflows is that key's fault, not the node's.
  const auto check_distances = [&](const char* key, const Position& from) {
    for (std::size_t i = 0; i < s.nodes.size(); ++i) {
      if (!std::isfinite(distance_m(from, s.nodes[i].position_m)) && std::isfinite(s.nodes[i].position_m.norm())) {
        throw SettingError(key, shortest_text(from.x()) + " " + shortest_text(from.y()),
                           "the distance from it to node-" + std::to_string(i + 1) + " is not finite");
      }
    }
  };
  check_distances("uav.start_m", s.uav.start_m);
  for (const Position& base : fleet.bases) check_distances("fleet.base", base);
  if (fleet.uavs > 1) {
    if (!s.platform_file.empty()) {
      throw SettingError("fleet.uavs", uavs, "a fleet flies on the platform built in code (platform names a file with one UAV host)");
    }
    if (s.mission.mode == Scenario::Mission::Mode::rounds) {
      throw SettingError("fleet.uavs", uavs, "the rounds mode (mission.mode = rounds) flies one UAV");
    }
    if (s.training.engine == TrainingEngine::model) {
      throw SettingError("fleet.uavs", uavs,
                         "a fleet trains in the simulation, where its UAVs fly at the same time (training.engine = "
                         "model flies one UAV)");
    }
    if (fleet.mode == Scenario::Fleet::Mode::partition && fleet.uavs > static_cast<int>(s.nodes.size())) {
      throw SettingError("fleet.uavs", uavs,
                         "the partition mode gives every UAV at least one node, and the scenario has " +
                             std::to_string(s.nodes.size()));
    }
  }
  if (s.radio.model == RadioModel::a2g) {
    if (!(s.altitude_m() > 0.0)) {
      throw SettingError("uav.altitude_m", shortest_text(s.altitude_m()),
                         "must be > 0 with radio.model = a2g (the channel's distance to the node below would be 0)");
    }
    if (!s.platform_file.empty()) {
      throw SettingError("radio.model", "a2g", "the a2g channel sets the links of the platform built in code: drop platform");
    }
    const double rate_bps = scenario_channel(s).rate_below_bps();
    if (!(rate_bps > 0.0) || !std::isfinite(rate_bps)) {
      Scenario low = s;  // the same channel 1 m above the node: if its rate is fine, the altitude is at fault
      low.uav.altitude_m = 1.0;
      const double low_rate_bps = scenario_channel(low).rate_below_bps();
      if (low_rate_bps > 0.0 && std::isfinite(low_rate_bps)) {
        throw SettingError("uav.altitude_m", shortest_text(s.altitude_m()),
                           "the a2g channel gives the node below a rate of " + shortest_text(rate_bps) +
                               " bit/s from this altitude: it must be finite and > 0 (fly lower)");
      }
      throw SettingError("radio.model", "a2g",
                         "the channel gives the node below a rate of " + shortest_text(rate_bps) +
                             " bit/s: it must be finite and > 0 (check radio.bandwidth_hz and radio.tx_power_dbm)");
    }
  }
  check_random_channel(s);
  if (s.radio.channels > 0) {
    const std::string channels = std::to_string(s.radio.channels);
    const std::string key = "radio.channels";
    if (s.radio.model != RadioModel::a2g) {
      throw SettingError(key, channels, "needs radio.model = a2g (interference is received power over path loss)");
    }
    if (s.radio.range_m > 0.0 || s.radio.in_flight.enabled() || s.radio.randomness.any()) {
      throw SettingError(key, channels,
                         "interference does not combine with the shared medium, collection in flight or the random "
                         "channel yet (it sets the rates of uploads hovering over their nodes)");
    }
  }
  if (s.radio.in_flight.enabled()) {
    const std::string range = shortest_text(s.radio.in_flight.range_m);
    const std::string key = "radio.in_flight_range_m";
    if (!s.platform_file.empty()) throw SettingError(key, range, "collection in flight needs the platform built in code: drop platform");
    if (s.radio.range_m > 0.0) {
      throw SettingError(key, range, "collection in flight does not combine with the shared medium (radio.range_m > 0) yet");
    }
    if (s.radio.randomness.any()) {
      throw SettingError(key, range,
                         "collection in flight does not combine with the random channel (radio.los, shadowing_db, "
                         "fading) yet: its steps follow the mean channel");
    }
    if (!s.faults.empty()) {
      throw SettingError(key, range, "collection in flight does not combine with [faults] (their model predicts hovers)");
    }
    if (s.mission.mode == Scenario::Mission::Mode::rounds) {
      throw SettingError(key, range, "the rounds mode (mission.mode = rounds) collects while hovering only");
    }
  }
  if (s.radio.range_m > 0.0) {
    const std::string range = shortest_text(s.radio.range_m);
    if (!s.platform_file.empty()) {
      throw SettingError("radio.range_m", range, "the shared medium needs the platform built in code: drop platform");
    }
    if (!s.faults.empty()) {
      throw SettingError("radio.range_m", range,
                         "the shared medium does not combine with [faults] (their model predicts one upload at a time)");
    }
    if (s.mission.mode == Scenario::Mission::Mode::rounds) {
      throw SettingError("radio.range_m", range, "the rounds mode (mission.mode = rounds) flies without the shared medium");
    }
  }
}

}  // namespace

// ---- the line index -----------------------------------------------------------------------------------

LineIndex index_lines(const std::string& text, const std::string& source) {
  LineIndex index;
  std::istringstream in(text);
  std::string raw;
  std::string prefix;
  for (int number = 1; std::getline(in, raw); ++number) {
    std::string line = raw;
    if (auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    line = trim(line);
    if (line.empty()) continue;
    if (line.front() == '[' && line.back() == ']') {
      const std::string section = line.substr(1, line.size() - 2);
      if (section.empty() || section.find_first_of(" \t[]=") != std::string::npos) {
        throw InputError(source + ":" + std::to_string(number) + ": malformed section header '" + trim(raw) + "'");
      }
      prefix = section + ".";
      continue;
    }
    const auto equals = line.find('=');
    if (equals == std::string::npos || trim(line.substr(0, equals)).empty()) {
      throw InputError(source + ":" + std::to_string(number) + ": malformed line '" + trim(raw) +
                       "': expected 'key = value' or '[section]'");
    }
    const std::string key = prefix + trim(line.substr(0, equals));
    index.lines[key].push_back(number);
    if (key == "plugin") index.plugins.emplace_back(trim(line.substr(equals + 1)), number);
  }
  return index;
}

ScenarioPluginLoader& plugin_loader() {
  static ScenarioPluginLoader loader;
  return loader;
}

void load_named_plugins(const LineIndex& index, const std::string& source, const std::string& base_dir) {
  if (!plugin_loader()) return;
  for (const auto& [path, line] : index.plugins) {
    try {
      if (path.empty()) throw InputError("plugin needs a path: plugin = PATH.so");
      plugin_loader()(relative_to(base_dir, path));
    } catch (const InputError& e) {
      throw InputError(source + ":" + std::to_string(line) + ": " + e.what());
    }
  }
}

// ---- reading ------------------------------------------------------------------------------------------

void store_command_line(const po::parsed_options& cli, po::variables_map& vm) {
  try {
    po::store(cli, vm);
  } catch (const po::multiple_occurrences& e) {
    throw InputError("command line: " + e.get_option_name() + " is given more than once");
  } catch (po::error& e) {
    throw InputError("command line: " + program_options_message(e));
  }
}

Scenario read(const std::string& text, const std::string& source, const std::string& base_dir,
              const po::parsed_options* cli, SettingSources& sources) {
  const LineIndex index = index_lines(text, source);
  load_named_plugins(index, source, base_dir);  // first: their policies' keys are keys of the file
  const po::options_description keys = key_options();

  std::set<std::string> from_cli;
  if (cli != nullptr) {
    for (const auto& option : cli->options) from_cli.insert(option.string_key);
  }

  po::variables_map vm;
  if (cli != nullptr) store_command_line(*cli, vm);
  std::istringstream in(text);
  try {
    po::store(po::parse_config_file(in, keys, false), vm);
  } catch (const po::multiple_occurrences& e) {
    const auto& at = index.lines.at(e.get_option_name());
    throw InputError(source + ":" + std::to_string(at.size() > 1 ? at[1] : at[0]) + ": " + e.get_option_name() +
                     " is given more than once (first at line " + std::to_string(at[0]) + ")");
  } catch (const po::unknown_option& e) {
    const std::string key = e.get_option_name();
    throw InputError(source + ":" + std::to_string(index.first(key)) + ": unknown key '" + key +
                     "' (uavsim --help lists the keys)");
  } catch (po::error& e) {
    throw InputError(source + ": " + program_options_message(e));
  }

  sources.set_default(source);
  for (const auto& [key, lines] : index.lines) sources.set(key, source + ":" + std::to_string(lines.front()));
  for (const auto& key : from_cli) sources.set(key, "command line");

  Scenario scenario;
  try {
    for (const Setting& s : settings()) {
      if (!vm.count(s.key)) continue;
      if (s.repeated) {
        s.apply(scenario, vm[s.key].as<std::vector<std::string>>());
      } else {
        s.apply(scenario, {vm[s.key].as<std::string>()});
      }
    }
    for (const PolicyInfo* info : PolicyRegistry::global().all()) {
      const std::string section = PolicyRegistry::section_of(info->name);
      std::map<std::string, std::string> values;
      for (const PolicyOption& option : info->options) {
        const std::string key = section + "." + option.key;
        values[option.key] = vm.count(key) ? vm[key].as<std::string>() : option.default_value;
        // A file named in the scenario file is found from the file's folder (the command line's, from the
        // working directory); the default is a keyword, not a path.
        if (option.path && vm.count(key) && !from_cli.count(key) && values[option.key] != option.default_value) {
          values[option.key] = relative_to(base_dir, values[option.key]);
        }
      }
      scenario.policy_options[section] = PolicyOptions(section, info->options, std::move(values));  // checks them
    }
    if (scenario.nodes.empty()) throw SettingError("nodes.node", "", "the scenario needs at least one node");
    for (std::size_t i = 0; i < scenario.nodes.size(); ++i) {
      const NodeEnergyParams energy = node_params(scenario, static_cast<int>(i)).energy;
      if (energy.initial_charge_j() > energy.capacity_j) {
        throw SettingError(scenario.nodes[i].overrides.count("initial_j") ? "nodes.node" : "nodes.initial_j",
                           shortest_text(energy.initial_charge_j()),
                           "node-" + std::to_string(i + 1) + " would start with more than its battery holds (" +
                               shortest_text(energy.capacity_j) + " J)");
      }
    }
    check_fleet_and_radio(scenario);
    const EpsilonSchedule& epsilon = scenario.training.schedule.epsilon;
    if (epsilon.hold_episodes > epsilon.zero_episode) {
      throw SettingError("training.epsilon_hold", std::to_string(epsilon.hold_episodes),
                         "must be <= training.epsilon_zero (" + std::to_string(epsilon.zero_episode) + ")");
    }
  } catch (const SettingError& e) {
    throw InputError(sources.describe(e));
  }

  if (!scenario.platform_file.empty() && !from_cli.count("platform")) {
    scenario.platform_file = relative_to(base_dir, scenario.platform_file);
  }
  for (std::string& plugin : scenario.plugins) plugin = relative_to(base_dir, plugin);
  return scenario;
}

po::parsed_options parse_overrides(const std::vector<std::string>& args, const po::options_description& description,
                                   const po::positional_options_description* positional) {
  try {
    po::command_line_parser parser(args);
    parser.options(description).style(kCommandLineStyle);
    if (positional != nullptr) parser.positional(*positional);
    return parser.run();
  } catch (po::error& e) {
    throw InputError("command line: " + program_options_message(e));
  }
}

}  // namespace reader

std::string SettingSources::where(const std::string& key) const {
  auto it = where_.find(key);
  return it == where_.end() ? default_ : it->second;
}

Scenario read_scenario(std::istream& in, const std::string& source, const std::vector<std::string>& overrides,
                       SettingSources* sources) {
  std::ostringstream text;
  text << in.rdbuf();
  std::vector<std::string> args;
  for (const std::string& o : overrides) args.push_back("--" + o);
  const po::options_description keys = reader::key_options();  // parsed options point into it: keep it alive
  const po::parsed_options cli = reader::parse_overrides(args, keys, nullptr);
  SettingSources local;
  return reader::read(text.str(), source, "", &cli, sources ? *sources : local);
}

void set_scenario_plugin_loader(ScenarioPluginLoader loader) { reader::plugin_loader() = std::move(loader); }

const char* default_scenario_text() { return kDefaultScenarioText; }

}  // namespace uavsim
