#include "plugins.hpp"

#include "uavsim/common/errors.hpp"
#include "uavsim/policy/plugin.hpp"

namespace uavsim::cli {

void load_plugins(std::vector<std::string>& args) {
  static const std::string kOption = "--plugin";
  std::vector<std::string> rest;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == kOption) {
      if (i + 1 == args.size() || args[i + 1].rfind("--", 0) == 0) {
        throw InputError("command line: --plugin needs a path: --plugin=PATH.so");
      }
      load_policy_plugin(args[++i]);
    } else if (arg.rfind(kOption + "=", 0) == 0) {
      const std::string path = arg.substr(kOption.size() + 1);
      if (path.empty()) throw InputError("command line: --plugin needs a path: --plugin=PATH.so");
      load_policy_plugin(path);
    } else {
      rest.push_back(arg);
    }
  }
  args = std::move(rest);
}

}  // namespace uavsim::cli
