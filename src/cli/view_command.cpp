// uavsim view: writes the replay page of a run's outputs (replay_page.hpp; docs/view.md), atomically.

#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "replay_page.hpp"
#include "uavsim/common/atomic_file.hpp"
#include "uavsim/common/errors.hpp"

namespace uavsim {

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace {

constexpr const char* kViewUsage =
    "usage: uavsim view OUTPUT_DIR [--html=FILE]\n\n"
    "Writes one self-contained HTML page (nothing fetched from the network) that replays the evaluation of\n"
    "the run whose --output directory is OUTPUT_DIR (the rounds, in the rounds mode), from its summary.json\n"
    "and trajectory.csv: the field to scale, each UAV's path and position, each node's state over time,\n"
    "battery swaps, uploads in range, the current leg's revenue and energy and the running totals, a policy\n"
    "selector. Open FILE#t=SECONDS to show that instant. `uavsim --output=DIR --view` writes DIR/replay.html\n"
    "after the run.\n\n";

po::options_description view_options() {
  po::options_description o("View options");
  o.add_options()("html", po::value<std::string>(), "FILE: where to write the page [OUTPUT_DIR/replay.html]")(
      "output-dir", po::value<std::string>(), "the run's --output directory (positional)")("help", "this help");
  return o;
}

}  // namespace

int view_command(const std::vector<std::string>& args) {
  try {
    for (const std::string& a : args) {
      if (a == "--help") {
        std::cout << kViewUsage << view_options();
        return 0;
      }
    }
    po::positional_options_description positional;
    positional.add("output-dir", 1);
    const SubcommandLine line = parse_subcommand_line(args, view_options(), positional);
    if (!line.pass_through.empty()) throw InputError("'" + line.pass_through.front() + "': unknown option");
    const po::variables_map& vm = line.options;
    if (!vm.count("output-dir")) throw InputError("needs the run's output directory: uavsim view OUTPUT_DIR");
    const fs::path dir = vm["output-dir"].as<std::string>();
    fs::path html = dir / "replay.html";
    if (vm.count("html")) {
      html = vm["html"].as<std::string>();
      if (html.empty()) throw InputError("--html needs a file name");
    }
    if (fs::is_directory(html)) throw InputError("--html=" + html.string() + ": is a directory");
    check_output_dir(html.has_parent_path() ? html.parent_path() : fs::path("."), "--html=" + html.string());
    const std::string page = replay_page(dir);  // before anything is created: bad input leaves nothing behind
    if (html.has_parent_path()) fs::create_directories(html.parent_path());
    write_file_atomically(html, page);
    return 0;
  } catch (const InputError& e) {
    std::cerr << "uavsim view: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "uavsim view: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace uavsim
