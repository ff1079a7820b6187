#pragma once
// How a fleet's partition mode ([fleet] mode = partition) splits the nodes among K UAVs before the mission.
// Both splits are balanced: the parts hold floor(n / K) or ceil(n / K) nodes (the first n mod K parts, in
// the order built, one more), so that no UAV is left with most of the work.
//
// - kmeans: balanced k-means, minimising the spread (the sum over the parts of the squared distances of their
//   nodes to their centroid). From several starts (the sectors below, rotated by a fraction of a sector
//   each): Lloyd's iterations with a balanced assignment step (nodes in decreasing order of regret, the
//   distance to their second-nearest centre less that to their nearest, each to its nearest centre with
//   room), then a local search of exchanges of two nodes between parts and moves of one node that keep the
//   sizes balanced, while one lowers the spread; the start of least spread wins. A heuristic (the balanced
//   problem is NP-hard in general); tests/fleet_model_test.cpp holds it to brute force on small layouts.
// - sectors: the nodes sorted by their angle around the centre of the bases (counter-clockwise, from the
//   largest angular gap between two neighbouring nodes, so that no part straddles a dense group), then cut
//   into K runs of consecutive nodes.
//
// Parts are then given to UAVs by a greedy matching: the UAV and part whose base and centroid are closest
// first (ties: the lowest UAV, then the lowest part). With every UAV at one base this is the parts' order.

#include <vector>

#include "uavsim/model/geometry.hpp"

namespace uavsim {

/// Balanced k-means: the UAV (0-based, into `bases`) of each node. Needs 1 <= bases.size() <= nodes.size().
std::vector<int> partition_kmeans(const std::vector<Position>& nodes_m, const std::vector<Position>& bases_m);

/// Equal-count sectors around the centre of the bases: the UAV of each node. Same needs.
std::vector<int> partition_sectors(const std::vector<Position>& nodes_m, const std::vector<Position>& bases_m);

/// The sum over the parts of the squared distances of their nodes to their centroid (what kmeans lowers).
double partition_spread_m2(const std::vector<Position>& nodes_m, const std::vector<int>& part, int parts);

}  // namespace uavsim
