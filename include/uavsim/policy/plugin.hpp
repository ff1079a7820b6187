#pragma once
/// @file
/// Policy plugins: a shared library, built against an installed uavsim (find_package(uavsim CONFIG),
/// target uavsim::model), that registers one or more policies in the same registry as the built-in ones.
/// `uavsim --plugin=PATH.so` loads it before the scenario is read, so its policies answer to --policy and
/// their options are scenario keys. A plugin defines its entry point with UAVSIM_POLICY_PLUGIN:
///
///     UAVSIM_POLICY_PLUGIN(registry) {
///       registry.add({"mine", "nearest node of the highest priority", {},
///                     [](const uavsim::PolicyContext& c) { return std::make_unique<Mine>(c.problem); }});
///     }
///
/// The policies' code stays in the process: a plugin is never unloaded. A plugin registers through the
/// registry it is given, not through static PolicyRegistrar objects (those would run at load time, before
/// the version check). docs/module.md has the details; examples/custom-policy/ is a complete plugin.

#include <string>

#include "uavsim/policy/registry.hpp"
#include "uavsim/version.hpp"

namespace uavsim {

/// The plugin ABI of this build: major * 1000 + minor. A plugin loads only into a uavsim of the same
/// major and minor version as the one it was built against (a patch release never changes a public
/// header, so it keeps the ABI).
inline constexpr int kPluginAbiVersion = kVersionMajor * 1000 + kVersionMinor;

/// The symbol of a plugin's ABI version: `extern "C" int uavsim_plugin_abi_version()`.
inline constexpr const char* kPluginAbiSymbol = "uavsim_plugin_abi_version";

/// The symbol of a plugin's entry point: `extern "C" void uavsim_register_policies(uavsim::PolicyRegistry&)`.
inline constexpr const char* kPluginEntryPoint = "uavsim_register_policies";

/// Loads the plugin at `path` (a file path, not searched for) and adds its policies to `registry`, all
/// or none. Loading the same file again does nothing. Throws InputError, one line naming the plugin,
/// if the file is missing or cannot be loaded, lacks a symbol, was built for another version, registers
/// no policy, or registers a name that is taken or malformed.
void load_policy_plugin(const std::string& path, PolicyRegistry& registry = PolicyRegistry::global());

}  // namespace uavsim

/// Defines a plugin's entry point: the ABI version symbol, then the signature of
/// `uavsim_register_policies`, whose body (following the macro) adds policies to `registry`.
#define UAVSIM_POLICY_PLUGIN(registry)                                                                           \
  extern "C" __attribute__((visibility("default"))) int uavsim_plugin_abi_version() {                         \
    return ::uavsim::kPluginAbiVersion;                                                                      \
  }                                                                                                          \
  extern "C" __attribute__((visibility("default"))) void uavsim_register_policies(::uavsim::PolicyRegistry& registry)
