#pragma once
// --plugin=PATH.so on the uavsim command line. Plugins are loaded before anything else reads the
// arguments: a plugin's policies must be registered before --policy is checked, and their options become
// scenario keys (INI and command line) that the reader has to know.

#include <string>
#include <vector>

namespace uavsim::cli {

/// Loads every plugin named by --plugin=PATH or --plugin PATH in `args` into the global policy registry,
/// in order, and removes those arguments. Throws InputError (one line) for a bad plugin.
void load_plugins(std::vector<std::string>& args);

}  // namespace uavsim::cli
