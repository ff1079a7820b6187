// uavsim generate: writes a random scenario file (study/generator.hpp), atomically, or prints it.

#include <charconv>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "study/generator.hpp"
#include "uavsim/common/atomic_file.hpp"
#include "uavsim/common/errors.hpp"

namespace uavsim {

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace {

// The usage text as it prints, in a raw literal.
constexpr const char* kGenerateUsage = R"usage(usage: uavsim generate [--nodes=N] [--cells=C|CXxCY|auto] [--cell-size-m=M] [--placement=cells|uniform]
                       [--priorities=LOW-HIGH] [--same-priority] [--data-bytes=LOW-HIGH] [--seed=S]
                       [--name=NAME] [--output=FILE] [--key=value ...]

Writes a random scenario: N nodes on distinct cells of a grid of CX x CY cells of M metres (at the cell
centres; --placement=uniform: anywhere in the grid's field), priorities drawn uniformly from LOW..HIGH
(--same-priority: one drawn for them all), each node's data to upload drawn uniformly from --data-bytes,
the UAV at the grid's corner (0, 0). --cells=auto is the paper's density, 6 cells a node: a square of
ceil(sqrt(6 N)) cells a side (78 for 1000 nodes). Any other
--key=value is a scenario key written into the file (--revenue.w1=300, --policy=greedy,double-q). The same
arguments give the same file. Without --output, the scenario goes to stdout.

)usage";

po::options_description generate_options() {
  po::options_description o("Generator options");
  o.add_options()("nodes", po::value<std::string>(), "N: nodes [6]")(
      "cells", po::value<std::string>(), "C, CXxCY or auto: the grid in cells [6, the paper's 6 x 6]")(
      "placement", po::value<std::string>(), "cells or uniform: nodes on cell centres or anywhere in the field [cells]")(
      "cell-size-m", po::value<std::string>(), "M: cell side in metres [50]")(
      "priorities", po::value<std::string>(), "LOW-HIGH or P: the priorities drawn [1-4]")(
      "same-priority", "one priority for every node, drawn from LOW..HIGH")(
      "data-bytes", po::value<std::string>(), "LOW-HIGH: each node's data drawn uniformly [nodes.data_bytes]")(
      "seed", po::value<std::string>(), "S: the layout's seed, also the scenario's seed [1]")(
      "name", po::value<std::string>(), "NAME: the scenario's name [random-N-seed-S]")(
      "output", po::value<std::string>(), "FILE: where to write it (atomically) [stdout]")("help", "this help");
  return o;
}

template <class Integer>
Integer integer(const std::string& option, const std::string& text) {
  Integer value{};
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size()) {
    throw InputError("--" + option + "=" + text + ": not an integer" +
                     (std::is_unsigned_v<Integer> ? " (non-negative)" : ""));
  }
  return value;
}

/// "6" -> (6, 6); "8x5" -> (8, 5).
std::pair<int, int> cells(const std::string& text) {
  const auto x = text.find('x');
  if (x == std::string::npos) {
    const int c = integer<int>("cells", text);
    return {c, c};
  }
  return {integer<int>("cells", text.substr(0, x)), integer<int>("cells", text.substr(x + 1))};
}

GeneratorSpec parse(const std::vector<std::string>& args, std::string& output) {
  const SubcommandLine line = parse_subcommand_line(args, generate_options(), {});
  const po::variables_map& vm = line.options;
  GeneratorSpec spec;
  if (vm.count("nodes")) spec.nodes = integer<int>("nodes", vm["nodes"].as<std::string>());
  if (vm.count("cells")) {
    const std::string text = vm["cells"].as<std::string>();
    if (text == "auto") {
      spec.cells_x = spec.cells_y = cells_per_side_for(std::max(spec.nodes, 1));
    } else {
      std::tie(spec.cells_x, spec.cells_y) = cells(text);
    }
  }
  if (vm.count("placement")) {
    const std::string text = vm["placement"].as<std::string>();
    if (text == "cells") {
      spec.placement = Placement::cells;
    } else if (text == "uniform") {
      spec.placement = Placement::uniform;
    } else {
      throw InputError("--placement=" + text + ": must be cells or uniform");
    }
  }
  if (vm.count("cell-size-m")) {
    const std::string text = vm["cell-size-m"].as<std::string>();
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), spec.cell_size_m);
    if (text.empty() || ec != std::errc() || end != text.data() + text.size()) {
      throw InputError("--cell-size-m=" + text + ": not a number");
    }
  }
  if (vm.count("priorities")) set_priorities(spec, vm["priorities"].as<std::string>());
  if (vm.count("same-priority")) spec.same_priority_share = 1.0;
  if (vm.count("data-bytes")) set_data_bytes(spec, vm["data-bytes"].as<std::string>());
  if (vm.count("seed")) spec.seed = integer<std::uint64_t>("seed", vm["seed"].as<std::string>());
  if (vm.count("name")) spec.name = vm["name"].as<std::string>();
  if (vm.count("output")) {
    output = vm["output"].as<std::string>();
    if (output.empty()) throw InputError("--output needs a file name");
  }
  for (const std::string& arg : line.pass_through) spec.keys.push_back(arg.substr(2));
  return spec;
}

}  // namespace

int generate_command(const std::vector<std::string>& args) {
  try {
    for (const std::string& a : args) {
      if (a == "--help") {
        std::cout << kGenerateUsage << generate_options();
        return 0;
      }
    }
    std::string output;
    const GeneratorSpec spec = parse(args, output);
    const std::string text = generate_scenario(spec);
    if (output.empty()) {
      std::cout << text;
      return 0;
    }
    const fs::path path(output);
    check_output_dir(path.has_parent_path() ? path.parent_path() : fs::path("."), "--output=" + output,
                     {path.filename().string()});
    write_files_atomically({{path, text}});  // its missing directories too, removed again on a failure
    return 0;
  } catch (const InputError& e) {
    std::cerr << "uavsim generate: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "uavsim generate: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace uavsim
