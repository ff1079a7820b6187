#include "commands.hpp"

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
