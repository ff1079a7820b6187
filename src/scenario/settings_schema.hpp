#pragma once
// The settings schema: every scenario key once, with its help, its default as text and how its value is
// checked and set. The INI reader, the command line and --help all read this one table; a policy's own
// keys come from the registry (policy_keys()). Private to libuavsim_scenario (not installed).

#include <boost/program_options.hpp>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "uavsim/scenario/scenario.hpp"

namespace uavsim::reader {

/// One scenario key.
struct Setting {
  std::string key;   ///< dotted: "uav.speed_mps"
  std::string help;  ///< one line for --help
  std::function<std::string(const Scenario&)> show;  ///< the value as text (the default, for --help)
  std::function<void(Scenario&, const std::vector<std::string>&)> apply;  ///< checks and sets; throws SettingError
  bool repeated = false;  ///< given once per item (nodes.node)
};

/// Every scenario key, in the order they are applied (nodes.node before the [faults] that name nodes).
const std::vector<Setting>& settings();

/// The setting of `key` (std::logic_error if there is none: a bug, not bad input).
const Setting& setting(const std::string& key);

/// Every policy section key: "double_q.selector" -> its declaration.
std::vector<std::pair<std::string, const PolicyOption*>> policy_keys();

/// Every scenario key and every policy section key as Boost.Program_options options.
boost::program_options::options_description key_options();

}  // namespace uavsim::reader
