#pragma once
// A policy's whole run: training episodes (learners only) under the epsilon schedule, then one
// evaluation round with exploration off and learning frozen.

#include "uavsim/run/episode.hpp"
#include "uavsim/run/epsilon_schedule.hpp"

namespace uavsim {

struct TrainingSchedule {
  int episodes = 8000;      ///< training episodes (0: evaluate only)
  EpsilonSchedule epsilon;  ///< exploration over those episodes
};

/// Trains `policy` in `world` (if it learns) and evaluates it; fills `record`.
void train_and_evaluate(const DecisionProblem& problem, double gamma, const TrainingSchedule& schedule, Policy& policy,
                        World& world, PolicyRecord& record);

}  // namespace uavsim
