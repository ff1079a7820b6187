// The generator draws from the project's Rng (std::mt19937_64 with its own transforms, common/rng.hpp) on
// a stream of its own ("generate"), so a layout depends only on its seed, not on the standard library.

#include "study/generator.hpp"

#include <charconv>
#include <cmath>
#include <map>
#include <numeric>
#include <sstream>

#include "text.hpp"
#include "uavsim/common/errors.hpp"
#include "uavsim/common/rng.hpp"
#include "uavsim/scenario/scenario_reader.hpp"

namespace uavsim {

namespace {

constexpr int kMaxCellsPerSide = 10000;
constexpr int kMaxNodes = 100000;  // what a scenario file of one line per node can sensibly hold

void check_spec(const GeneratorSpec& spec) {
  auto bad = [](const std::string& option, const std::string& value, const std::string& problem) {
    throw InputError("--" + option + "=" + value + ": " + problem);
  };
  if (spec.cells_x < 1 || spec.cells_x > kMaxCellsPerSide || spec.cells_y < 1 || spec.cells_y > kMaxCellsPerSide) {
    bad("cells", std::to_string(spec.cells_x) + "x" + std::to_string(spec.cells_y),
        "each side must be in 1.." + std::to_string(kMaxCellsPerSide));
  }
  const long long cells = static_cast<long long>(spec.cells_x) * spec.cells_y;
  if (spec.nodes < 1 || spec.nodes > kMaxNodes) {
    bad("nodes", std::to_string(spec.nodes), "must be in 1.." + std::to_string(kMaxNodes));
  }
  if (spec.placement == Placement::mixed) {
    bad("placement", "mixed", "one layout's nodes go on the cells or anywhere (mixed is uavsim train's, per layout)");
  }
  if (spec.placement == Placement::cells && spec.nodes > cells) {
    bad("nodes", std::to_string(spec.nodes), "more nodes than the " + std::to_string(cells) + " cells of the grid");
  }
  if (!(spec.cell_size_m > 0.0) || !std::isfinite(spec.cell_size_m)) {
    bad("cell-size-m", study_text::shortest_text(spec.cell_size_m), "must be > 0");
  }
  if (spec.min_priority < 1 || spec.max_priority > kMaxPriority || spec.min_priority > spec.max_priority) {
    bad("priorities", std::to_string(spec.min_priority) + "-" + std::to_string(spec.max_priority),
        "must be LOW-HIGH with 1 <= LOW <= HIGH <= " + std::to_string(kMaxPriority));
  }
  if (!(spec.same_priority_share >= 0.0 && spec.same_priority_share <= 1.0)) {
    bad("same-priority-share", study_text::shortest_text(spec.same_priority_share), "must be in 0..1");
  }
  const double low = spec.min_data_bytes;
  const double high = spec.max_data_bytes;
  if (low >= 0.0 && !(high >= low && high <= 1e15)) {
    bad("data-bytes", study_text::shortest_text(low) + "-" + study_text::shortest_text(high),
        "must be LOW-HIGH with 0 <= LOW <= HIGH <= 1e15");
  }
}

/// The draws that leave positions and priorities alone: each on a stream of its own, after them.
void draw_extras(const GeneratorSpec& spec, std::vector<NodeSpec>& nodes) {
  if (spec.same_priority_share > 0.0) {  // no stream is seeded for the default (uavsim train draws a layout an episode)
    Rng same = Rng::for_stream(spec.seed, "generate-same-priority");
    if (same.uniform01() < spec.same_priority_share) {
      const auto levels = static_cast<std::uint32_t>(spec.max_priority - spec.min_priority + 1);
      const int priority = spec.min_priority + static_cast<int>(same.below(levels));
      for (NodeSpec& node : nodes) node.priority = priority;
    }
  }
  if (spec.min_data_bytes >= 0.0) {
    Rng rng = Rng::for_stream(spec.seed, "generate-data");  // rounded to whole bytes, the scenario's unit
    for (NodeSpec& node : nodes) {
      node.overrides["data_bytes"] =
          std::round(spec.min_data_bytes + rng.uniform01() * (spec.max_data_bytes - spec.min_data_bytes));
    }
  }
}

/// How the header of a generated file says the share of one-priority layouts (nothing for 0).
std::string same_priority_option(double share) {
  if (share == 1.0) return " --same-priority";
  return share > 0.0 ? " --same-priority-share=" + study_text::shortest_text(share) : std::string();
}

/// "revenue.w1=30" -> ("revenue.w1", "30"), checked for what an INI line cannot hold.
std::pair<std::string, std::string> split_key(const std::string& text) {
  const auto equals = text.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw InputError("--" + text + ": expected --key=value with a scenario key (uavsim --help lists them)");
  }
  std::string key = text.substr(0, equals);
  std::string value = text.substr(equals + 1);
  if (key == "seed" || key == "name") throw InputError("--" + text + ": give the " + key + " with --" + key + "=");
  if (key == "nodes.node") throw InputError("--" + text + ": the generator writes the nodes; use --nodes=N");
  if (value.find_first_of("#\r\n") != std::string::npos) {
    throw InputError("--" + text + ": a scenario file value cannot hold '#' or a line break");
  }
  return {std::move(key), std::move(value)};
}

/// "LOW-HIGH" or "V" of --option, each bound parsed whole by from_chars.
template <class Number>
std::pair<Number, Number> range_of(const std::string& option, const std::string& text) {
  auto parse = [&](const std::string& part) {
    Number value{};
    auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
    if (part.empty() || ec != std::errc() || end != part.data() + part.size()) {
      throw InputError("--" + option + "=" + text + ": expected LOW-HIGH or one number");
    }
    return value;
  };
  const auto dash = text.find('-');
  const Number low = parse(text.substr(0, dash));
  return {low, dash == std::string::npos ? low : parse(text.substr(dash + 1))};
}

}  // namespace

void set_priorities(GeneratorSpec& spec, const std::string& text) {
  std::tie(spec.min_priority, spec.max_priority) = range_of<int>("priorities", text);
}

void set_data_bytes(GeneratorSpec& spec, const std::string& text) {
  std::tie(spec.min_data_bytes, spec.max_data_bytes) = range_of<double>("data-bytes", text);
  if (!(spec.min_data_bytes >= 0.0)) {
    throw InputError("--data-bytes=" + text + ": must be LOW-HIGH with 0 <= LOW <= HIGH");
  }
}

int cells_per_side_for(int nodes) {
  int side = 1;
  while (static_cast<long long>(side) * side < 6LL * nodes) ++side;
  return side;
}

std::vector<NodeSpec> generate_nodes(const GeneratorSpec& spec) {
  check_spec(spec);
  Rng rng = Rng::for_stream(spec.seed, "generate");
  const auto levels = static_cast<std::uint32_t>(spec.max_priority - spec.min_priority + 1);
  std::vector<NodeSpec> nodes(spec.nodes);
  if (spec.placement == Placement::uniform) {
    const double width_m = spec.cells_x * spec.cell_size_m;
    const double height_m = spec.cells_y * spec.cell_size_m;
    for (NodeSpec& node : nodes) {
      const double x = rng.uniform01() * width_m;
      const double y = rng.uniform01() * height_m;
      node.position_m = Position{x, y};
      node.priority = spec.min_priority + static_cast<int>(rng.below(levels));
    }
    draw_extras(spec, nodes);
    return nodes;
  }
  // Distinct cells: the first `nodes` places of a partial Fisher-Yates shuffle of all cells.
  std::vector<int> cells(static_cast<std::size_t>(spec.cells_x) * spec.cells_y);
  std::iota(cells.begin(), cells.end(), 0);
  for (int i = 0; i < spec.nodes; ++i) {
    const auto pick = i + rng.below(static_cast<std::uint32_t>(cells.size() - i));
    std::swap(cells[i], cells[pick]);
    const int cx = cells[i] % spec.cells_x;
    const int cy = cells[i] / spec.cells_x;
    nodes[i].position_m = Position{(cx + 0.5) * spec.cell_size_m, (cy + 0.5) * spec.cell_size_m};
    nodes[i].priority = spec.min_priority + static_cast<int>(rng.below(levels));
  }
  draw_extras(spec, nodes);
  return nodes;
}

std::string generate_scenario(const GeneratorSpec& spec) {
  check_spec(spec);
  const std::string name = spec.name.empty()
                               ? "random-" + std::to_string(spec.nodes) + "-seed-" + std::to_string(spec.seed)
                               : spec.name;
  if (name.find_first_of("#\r\n") != std::string::npos) throw InputError("--name=" + name + ": cannot hold '#' or a line break");

  std::ostringstream node_lines;
  for (const NodeSpec& node : generate_nodes(spec)) {
    node_lines << "node = " << study_text::shortest_text(node.position_m.x()) << " "
               << study_text::shortest_text(node.position_m.y()) << " " << node.priority;
    for (const auto& [key, value] : node.overrides) node_lines << " " << key << "=" << study_text::shortest_text(value);
    node_lines << "\n";
  }

  // The keys passed through, grouped by section in order of first appearance.
  std::vector<std::string> top_level;
  std::vector<std::string> section_order{"nodes"};
  std::map<std::string, std::vector<std::string>> sections;
  std::vector<std::string> overrides;
  for (const std::string& text : spec.keys) {
    auto [key, value] = split_key(text);
    overrides.push_back(key + "=" + value);
    const auto dot = key.find('.');
    if (dot == std::string::npos) {
      top_level.push_back(key + " = " + value);
      continue;
    }
    const std::string section = key.substr(0, dot);
    if (!sections.count(section) && section != "nodes") section_order.push_back(section);
    sections[section].push_back(key.substr(dot + 1) + " = " + value);
  }

  std::ostringstream text;
  text << "# Generated by uavsim generate --nodes=" << spec.nodes << " --cells=" << spec.cells_x << "x" << spec.cells_y
       << " --cell-size-m=" << study_text::shortest_text(spec.cell_size_m)
       << (spec.placement == Placement::uniform ? " --placement=uniform" : "") << " --priorities=" << spec.min_priority
       << "-" << spec.max_priority << same_priority_option(spec.same_priority_share)
       << (spec.min_data_bytes >= 0.0 ? " --data-bytes=" + study_text::shortest_text(spec.min_data_bytes) + "-" +
                                            study_text::shortest_text(spec.max_data_bytes)
                                      : std::string())
       << " --seed=" << spec.seed << "\n"
       << (spec.placement == Placement::uniform ? "# Nodes anywhere in the field, uniformly"
                                                : "# Nodes at distinct cell centres")
       << "; x_m y_m priority (1 low .. 4 very high).\n"
       << "name = " << name << "\n"
       << "seed = " << spec.seed << "\n";
  for (const std::string& line : top_level) text << line << "\n";
  for (const std::string& section : section_order) {
    text << "\n[" << section << "]\n";
    for (const std::string& line : sections[section]) text << line << "\n";
    if (section == "nodes") text << node_lines.str();
  }

  // Bad keys are reported as the command line's (the user typed them there), then the file is checked whole.
  std::istringstream nodes_only("[nodes]\n" + node_lines.str());
  read_scenario(nodes_only, "generated nodes", overrides);
  std::istringstream whole(text.str());
  read_scenario(whole, "generated scenario");
  return text.str();
}

}  // namespace uavsim
