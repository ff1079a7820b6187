#pragma once
// Reads a scenario from an INI file (Boost.Program_options) and the command line. Every key of the file
// is also a command-line option of the same dotted name, and the command line wins:
//
//   uavsim scenarios/paper-scenario2.ini --revenue.w1=30000 --output=out/dql1
//
// Errors are InputErrors with one line that names the file and line (or the command line), the key and
// the value.

#include <functional>
#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "uavsim/common/errors.hpp"
#include "uavsim/scenario/scenario.hpp"

namespace uavsim {

/// Where each setting came from, to say so in errors raised after reading (a policy's own options are
/// checked when the policy is built).
class SettingSources {
 public:
  /// Records that `key` came from `where`.
  void set(const std::string& key, std::string where) { where_[key] = std::move(where); }
  /// "scenarios/a.ini:12" or "command line"; for a key set nowhere, the scenario's source.
  std::string where(const std::string& key) const;
  /// Whether `key` was set in the file or on the command line (not left to its default).
  bool was_set(const std::string& key) const { return where_.count(key) > 0; }
  /// Where keys set nowhere are said to come from: the scenario's source.
  void set_default(std::string where) { default_ = std::move(where); }
  /// "where: key = 'value': problem"
  std::string describe(const SettingError& error) const { return one_line(where(error.key()) + ": " + error.what()); }

 private:
  std::map<std::string, std::string> where_;
  std::string default_;
};

/// The options of the uavsim command that are not scenario keys.
struct RunOptions {
  std::string output_dir;                 ///< --output: write the three files there
  std::string policy_in;                  ///< --policy-in: load the learners' tables from this file
  /// --policy-in-transfer: load --policy-in's tables even if the file was saved under other settings
  /// (they are listed in summary.json's policy_in).
  bool policy_in_transfer = false;
  std::string policy_out;                 ///< --policy-out: save the learners' tables to this file
  bool help = false;                      ///< --help
  bool version = false;                   ///< --version
  bool list_policies = false;             ///< --policy=help
  bool quiet = false;                     ///< --quiet
  std::vector<std::string> simgrid_args;  ///< --cfg=... and --log=..., for SimGrid's engine
};

/// What the command line asks for: the scenario, the run options, where each setting came from.
struct Invocation {
  Scenario scenario;  ///< read from the file (or the embedded default) and the command line
  RunOptions options;  ///< the options that are not scenario keys
  SettingSources sources;  ///< for errors raised after reading
};

/// Parses the uavsim command line: [SCENARIO.ini] [--key=value ...] [--output=DIR] [--cfg=...].
/// Without a scenario file, the embedded default (the paper's scenario 1) is read.
Invocation parse_command_line(const std::vector<std::string>& args);

/// Reads a scenario from `in` (named `source` in errors) with `overrides` ("key=value", as on the
/// command line without the dashes) winning over the file.
Scenario read_scenario(std::istream& in, const std::string& source, const std::vector<std::string>& overrides = {},
                       SettingSources* sources = nullptr);

/// What reading a scenario does with the policy plugins it names (`plugin = PATH.so`, PATH relative to the
/// file's folder): called with each path before the keys are read, so that the plugins' policies and
/// option keys are known to the file and to the command line. By default there is none, and the paths are
/// only recorded (Scenario::plugins); the uavsim command sets load_policy_plugin. An InputError it throws
/// is reported with the file and line.
using ScenarioPluginLoader = std::function<void(const std::string& path)>;

/// Sets the loader of the plugins that scenario files name (an empty function: none).
void set_scenario_plugin_loader(ScenarioPluginLoader loader);

/// The text of --help: usage, run options, and every scenario key with its default.
std::string help_text();

/// The text of --policy=help: every registered policy with its summary and its options.
std::string policy_help_text();

/// The embedded default scenario (scenarios/paper-scenario1.ini).
const char* default_scenario_text();

}  // namespace uavsim
