#pragma once
// Helpers shared by the tests: generated scenarios and a run in the engine-free model world.

#include <vector>

#include "uavsim/common/rng.hpp"
#include "uavsim/model/decision_problem.hpp"

namespace uavsim::test {

/// n nodes on distinct cell centres of a grid of `cells` x `cells` cells of 50 m, random priorities
/// 1..4, the UAV at (0, 0), Table I and the default weights unless `weights` says otherwise.
inline DecisionProblem::Config random_grid_problem(Rng& rng, int n, int cells = 6, RevenueWeights weights = {}) {
  DecisionProblem::Config config;
  config.weights = weights;
  std::vector<int> free_cells(cells * cells);
  for (int i = 0; i < cells * cells; ++i) free_cells[i] = i;
  for (int i = 0; i < n; ++i) {
    const auto pick = rng.below(static_cast<std::uint32_t>(free_cells.size()));
    const int cell = free_cells[pick];
    free_cells.erase(free_cells.begin() + pick);
    NodeSite site;
    site.position_m = {25.0 + 50.0 * (cell % cells), 25.0 + 50.0 * (cell / cells)};
    site.priority = 1 + static_cast<int>(rng.below(4));
    config.nodes.push_back(site);
  }
  return config;
}

}  // namespace uavsim::test
