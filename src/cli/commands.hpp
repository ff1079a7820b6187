#pragma once
// uavsim's subcommands: `uavsim sweep ...` (docs/studies.md), `uavsim generate ...` and `uavsim train ...`
// (docs/scaling.md), `uavsim view ...` (docs/view.md). Each returns the
// process's exit status: 0 success, 2 bad arguments (one line on stderr), 1 anything else.

#include <boost/program_options.hpp>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "uavsim/common/atomic_file.hpp"  // check_output_dir, check_output_file

namespace uavsim {

/// If argv[1] names a subcommand, runs it with the rest of the arguments and returns its exit status.
std::optional<int> run_subcommand(int argc, char** argv);

/// A subcommand's own options, and the --key=value arguments it does not know (scenario keys, --cfg=...),
/// which it passes on. InputError on a malformed command line.
struct SubcommandLine {
  boost::program_options::variables_map options;
  std::vector<std::string> pass_through;
};
SubcommandLine parse_subcommand_line(const std::vector<std::string>& args,
                                     const boost::program_options::options_description& options,
                                     const boost::program_options::positional_options_description& positional);

int sweep_command(const std::vector<std::string>& args);
int generate_command(const std::vector<std::string>& args);
int train_command(const std::vector<std::string>& args);
int view_command(const std::vector<std::string>& args);

}  // namespace uavsim
