#include "commands.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "common/program_options_message.hpp"
#include "uavsim/common/atomic_file.hpp"
#include "uavsim/common/errors.hpp"

namespace uavsim {

namespace po = boost::program_options;

std::optional<int> run_subcommand(int argc, char** argv) {
  if (argc < 2) return std::nullopt;
  const std::vector<std::string> rest(argv + 2, argv + argc);
  if (std::strcmp(argv[1], "sweep") == 0) return sweep_command(rest);
  if (std::strcmp(argv[1], "generate") == 0) return generate_command(rest);
  if (std::strcmp(argv[1], "train") == 0) return train_command(rest);
  if (std::strcmp(argv[1], "view") == 0) return view_command(rest);
  return std::nullopt;
}

namespace {

/// Whether an entry can be created in the existing directory `dir`: one is made and removed at once (access()
/// would let root through on /proc, where nothing can be created); its error otherwise.
std::string creation_error(const std::filesystem::path& dir) {
  std::string probe = (dir / ".uavsim-probe-XXXXXX").string();
  if (::mkdtemp(probe.data()) == nullptr) return std::strerror(errno);
  ::rmdir(probe.c_str());
  return "";
}

}  // namespace

void check_output_dir(const std::filesystem::path& dir, const std::string& option,
                      const std::vector<std::string>& files) {
  std::filesystem::path existing = std::filesystem::absolute(dir).lexically_normal();
  std::error_code ec;
  while (!std::filesystem::exists(existing, ec) && existing.has_relative_path()) existing = existing.parent_path();
  if (!std::filesystem::is_directory(existing, ec)) {
    throw InputError(option + ": " + existing.string() + " is not a writable directory");  // as python/uavsim says
  }
  if (const std::string error = creation_error(existing); !error.empty()) {
    throw InputError(option + ": " + existing.string() + " is not a writable directory (" + error + ")");
  }
  for (const std::string& file : files) check_replaceable_file(dir / file, option);
}

void check_output_file(const std::filesystem::path& path, const std::string& option) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::exists(dir, ec)) throw InputError(option + ": the directory " + dir.string() + " does not exist");
  check_output_dir(dir, option, {path.filename().string()});
}

SubcommandLine parse_subcommand_line(const std::vector<std::string>& args, const po::options_description& options,
                                     const po::positional_options_description& positional) {
  // The same style as uavsim's own command line: long options only, no guessed abbreviations.
  constexpr int kStyle = po::command_line_style::allow_long | po::command_line_style::long_allow_adjacent |
                         po::command_line_style::long_allow_next;
  SubcommandLine line;
  try {
    const po::parsed_options parsed =
        po::command_line_parser(args).options(options).positional(positional).style(kStyle).allow_unregistered().run();
    po::store(parsed, line.options);
    for (const po::basic_option<char>& option : parsed.options) {
      if (!option.unregistered) continue;
      // Passed on only in the --key=value form, so that no value can be taken for a positional argument.
      if (option.original_tokens.size() != 1 || option.original_tokens[0].rfind("--", 0) != 0) {
        std::string text;
        for (const std::string& t : option.original_tokens) text += (text.empty() ? "" : " ") + t;
        throw InputError("'" + text + "': unknown option (scenario keys take the form --key=value)");
      }
      line.pass_through.push_back(option.original_tokens[0]);
    }
  } catch (po::error& e) {
    throw InputError(program_options_message(e));
  }
  return line;
}

}  // namespace uavsim
