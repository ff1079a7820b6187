#pragma once
// Positions on the ground plane, in metres. The UAV flies at a fixed altitude above the nodes, so only
// the horizontal distance matters to flight time and energy.

#include <Eigen/Core>

namespace uavsim {

/// A point on the ground plane: x and y in metres.
using Position = Eigen::Vector2d;

/// Straight-line distance between two points, in metres.
inline double distance_m(const Position& a, const Position& b) { return (a - b).norm(); }

}  // namespace uavsim
