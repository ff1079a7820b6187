#pragma once
/// @file
/// Where a layout's nodes go: the generator (uavsim generate) places one layout's nodes on the cell
/// centres or anywhere in the field; uavsim train draws each layout one way or the other (mixed).

namespace uavsim {

/// Where the nodes of a layout go.
enum class Placement {
  cells,    ///< on distinct cell centres of the grid (the paper's layouts)
  uniform,  ///< anywhere in the grid's field, uniformly
  mixed,    ///< of many layouts: each on the cells or uniform, half and half (not one layout's placement)
};

}  // namespace uavsim
