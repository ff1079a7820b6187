// Loading a policy plugin: dlopen the file, check the ABI version it was built for, let it register into a
// staging registry, and move its policies into the real one only if every name is free. Errors are one
// line naming the plugin; a plugin is never unloaded (its policies' code must stay mapped).

#include "uavsim/policy/plugin.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <mutex>
#include <set>
#include <utility>

#include "uavsim/common/errors.hpp"

namespace uavsim {

namespace {

std::string describe_abi(int abi) { return std::to_string(abi / 1000) + "." + std::to_string(abi % 1000); }

}  // namespace

void load_policy_plugin(const std::string& path, PolicyRegistry& registry) {
  const std::string where = "plugin '" + path + "'";
  std::error_code error;
  if (path.empty()) throw InputError("plugin: no path given");
  if (!std::filesystem::is_regular_file(path, error)) throw InputError(where + ": no such file");
  const std::string canonical = std::filesystem::canonical(path, error).string();
  if (error) throw InputError(where + ": " + error.message());

  static std::mutex mutex;
  static std::set<std::pair<const PolicyRegistry*, std::string>> loaded;
  const std::lock_guard<std::mutex> lock(mutex);
  if (loaded.count({&registry, canonical}) != 0) return;

  // RTLD_NOW: an undefined symbol is an error here rather than a crash at the first call.
  void* handle = ::dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* message = ::dlerror();
    throw InputError(where + ": cannot load: " + (message != nullptr ? message : "unknown error"));
  }
  // Once loaded, the handle is kept even when the plugin is refused: static objects of a plugin may have
  // registered callbacks, and unmapping their code would leave them dangling.
  auto* abi_version = reinterpret_cast<int (*)()>(::dlsym(handle, kPluginAbiSymbol));
  if (abi_version == nullptr) {
    throw InputError(where + ": not a uavsim plugin (no symbol " + kPluginAbiSymbol +
                     "; define its entry point with UAVSIM_POLICY_PLUGIN)");
  }
  const int abi = abi_version();
  if (abi != kPluginAbiVersion) {
    throw InputError(where + ": built for uavsim " + describe_abi(abi) + ", this is uavsim " + kVersion +
                     " (rebuild the plugin against uavsim " + describe_abi(kPluginAbiVersion) + ")");
  }
  auto* register_policies = reinterpret_cast<void (*)(PolicyRegistry&)>(::dlsym(handle, kPluginEntryPoint));
  if (register_policies == nullptr) throw InputError(where + ": no symbol " + kPluginEntryPoint);

  PolicyRegistry staging;
  try {
    register_policies(staging);
  } catch (const std::exception& e) {
    throw InputError(where + ": " + e.what());
  }
  const std::vector<const PolicyInfo*> policies = staging.all();
  if (policies.empty()) throw InputError(where + ": registers no policy");
  for (const PolicyInfo* info : policies) {
    if (registry.find(info->name) != nullptr) {
      throw InputError(where + ": policy '" + info->name + "' is already registered");
    }
  }
  for (const PolicyInfo* info : policies) registry.add(*info);
  loaded.insert({&registry, canonical});
}

}  // namespace uavsim
