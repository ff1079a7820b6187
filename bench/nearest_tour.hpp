#pragma once
// The nearest-neighbour tour of a TourProblem: the planner benchmarks' starting point and yardstick.

#include <vector>

#include "uavsim/plan/tour_problem.hpp"

namespace uavsim::bench {

/// The tour that always flies to the nearest waiting node (ties to the lower index).
inline std::vector<int> nearest_neighbour(const TourProblem& p) {
  std::vector<bool> served(static_cast<std::size_t>(p.node_count), false);
  std::vector<int> order;
  int from = 0;
  for (int k = 0; k < p.node_count; ++k) {
    int best = -1;
    for (int node = 0; node < p.node_count; ++node) {
      if (!served[node] && (best < 0 || p.leg_time_s(from, node) < p.leg_time_s(from, best))) best = node;
    }
    served[best] = true;
    order.push_back(best);
    from = best + 1;
  }
  return order;
}

}  // namespace uavsim::bench
