#pragma once
// What the scenario file's reader (scenario_reader.cpp) and the uavsim command line's parser
// (src/scenario/command_line.cpp) share: the command-line style, the line index of a file, the plugins a file
// names, and reading a file's text with parsed command-line options winning. Private to libuavsim_scenario.

#include <boost/program_options.hpp>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "uavsim/scenario/scenario_reader.hpp"

namespace uavsim::reader {

/// Long options only: no guessing of abbreviations, no short options.
inline constexpr int kCommandLineStyle = boost::program_options::command_line_style::allow_long |
                                         boost::program_options::command_line_style::long_allow_adjacent |
                                         boost::program_options::command_line_style::long_allow_next;

/// Where each key of a file stands (1-based lines; every occurrence).
struct LineIndex {
  std::map<std::string, std::vector<int>> lines;  ///< key -> its lines
  std::vector<std::pair<std::string, int>> plugins;  ///< the `plugin` values, with their lines

  /// The first line of `key` (0: not in the file).
  int first(const std::string& key) const {
    auto it = lines.find(key);
    return it == lines.end() ? 0 : it->second.front();
  }
};

/// Indexes the lines of a file's `text` (named `source` in errors): InputError on a malformed line.
LineIndex index_lines(const std::string& text, const std::string& source);

/// The loader set by set_scenario_plugin_loader (empty: none).
ScenarioPluginLoader& plugin_loader();

/// Loads the plugins the file names (if a loader is set), before its keys and the command line's are read.
void load_named_plugins(const LineIndex& index, const std::string& source, const std::string& base_dir);

/// Stores parsed command-line options; an option given twice is bad input, like any other.
void store_command_line(const boost::program_options::parsed_options& cli, boost::program_options::variables_map& vm);

/// Parses `args` as command-line options of `description` (InputError naming the command line).
boost::program_options::parsed_options parse_overrides(
    const std::vector<std::string>& args, const boost::program_options::options_description& description,
    const boost::program_options::positional_options_description* positional);

/// Reads `text` (named `source`; relative paths from `base_dir`) with `cli` (already-parsed command-line
/// options, may be null) winning, into a Scenario; records where each key came from in `sources`.
Scenario read(const std::string& text, const std::string& source, const std::string& base_dir,
              const boost::program_options::parsed_options* cli, SettingSources& sources);

}  // namespace uavsim::reader
