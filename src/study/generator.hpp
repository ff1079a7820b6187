#pragma once
// Random scenario files: n nodes on distinct cells of a grid (at the cell centres) or anywhere in the
// grid's field (uniformly), random priorities, the UAV at the grid's corner (0, 0) unless told otherwise,
// and any other scenario key passed through. The same spec and seed give the same file, byte for byte,
// with any standard library.

#include <cstdint>
#include <string>
#include <vector>

#include "uavsim/model/placement.hpp"
#include "uavsim/scenario/scenario.hpp"

namespace uavsim {

/// What to generate.
struct GeneratorSpec {
  int nodes = 6;                 ///< with cells placement: distinct cells, at most cells_x * cells_y
  int cells_x = 6;               ///< the paper's 6 x 6 grid
  int cells_y = 6;
  Placement placement = Placement::cells;  ///< on the cell centres, or anywhere in the field (not mixed)
  double cell_size_m = 50.0;     ///< Table I
  int min_priority = 1;          ///< priorities drawn uniformly in [min, max], within 1..4
  int max_priority = 4;
  /// The chance, per layout (drawn from its seed), that every node gets one priority, drawn from [min, max]:
  /// the state the rounds mode reaches when equal drain gives every node the same residual-energy priority
  /// (1: always, `uavsim generate --same-priority`; 0: never, each node draws its own). The positions are
  /// those of the same seed without it.
  double same_priority_share = 0.0;
  /// Each node's data to upload (nodes.data_bytes, written as the node's own key) drawn uniformly in
  /// [min, max] whole bytes, as the rounds mode's uploads differ from node to node; min < 0: not drawn, every
  /// node has the scenario's nodes.data_bytes. The positions and priorities are those of the same seed without it.
  double min_data_bytes = -1.0;
  double max_data_bytes = -1.0;
  std::uint64_t seed = 1;        ///< the layout's seed, also written as the scenario's seed
  std::string name;              ///< empty: "random-<nodes>-seed-<seed>"
  std::vector<std::string> keys; ///< other scenario keys, "section.key=value" as on the uavsim command line
};

/// The side, in cells, of the square grid with the paper's density for `nodes` nodes: 6 cells a node,
/// ceil(sqrt(6 n)) (6 for the paper's 6 nodes).
int cells_per_side_for(int nodes);

/// `--priorities=LOW-HIGH` (or P) and `--data-bytes=LOW-HIGH` (or B), as uavsim generate and uavsim train
/// take them, into `spec`. Throws InputError naming the option and its text; the ranges' bounds are checked
/// with the rest of the spec.
void set_priorities(GeneratorSpec& spec, const std::string& text);
void set_data_bytes(GeneratorSpec& spec, const std::string& text);

/// The nodes of a layout, drawn as generate_scenario() draws them (the same spec gives the same nodes).
/// Throws InputError for a bad spec.
std::vector<NodeSpec> generate_nodes(const GeneratorSpec& spec);

/// The scenario file's text. Throws InputError for a bad spec or a bad key (naming it and its value);
/// the text read back as a scenario is checked before it is returned.
std::string generate_scenario(const GeneratorSpec& spec);

}  // namespace uavsim
