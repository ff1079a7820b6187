#pragma once
// What the runs of policies (mission.hpp, rounds.hpp) take of a scenario: run/ has settings types of its own,
// and scenario/ (above it) builds them from a Scenario (run_settings() in scenario/scenario.hpp), so that
// run/ never includes scenario/.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "uavsim/model/priority.hpp"
#include "uavsim/policy/registry.hpp"
#include "uavsim/run/training.hpp"

namespace uavsim {

/// [mission]: what a run is: independent episodes (the paper's experiments) or rounds of continuous
/// operation (the paper's system model). Scenario::Mission is this type.
struct MissionSettings {
  /// Independent episodes from the initial state, or rounds of continuous operation.
  enum class Mode { episodes, rounds };
  /// Where the priorities of a round come from.
  enum class Priorities { residual, fixed };
  Mode mode = Mode::episodes;      ///< mission.mode
  int rounds = 10;                 ///< rounds mode: how many
  double round_interval_s = 600.0;  ///< rounds mode: landed at the base between rounds
  double epsilon = 0.0;            ///< rounds mode: learners' exploration
  bool learning = true;            ///< rounds mode: learners go on learning ("updated ... continuously")
  Priorities priorities = Priorities::residual;  ///< from the residual energy the nodes reported, or fixed
  int drop_after_failures = 2;     ///< rounds mode: consecutive failed visits before a node counts as dead
  /// Rounds mode: learners' training episodes in the engine-free model, from the next round's state (the
  /// priorities just learned), before each round (Dyna-style planning; 0: learn from the rounds alone).
  int replan_episodes = 0;
};

/// What make_policy_runs, run_policies and run_rounds use of a scenario. The policies keep references to
/// `learning` and their section of `policy_options` while they are built: keep the settings alive as long
/// as the runs made from them.
struct RunSettings {
  std::vector<std::string> policies;  ///< registry names, run in this order, each from the same start
  std::map<std::string, PolicyOptions> policy_options;  ///< each policy's own section, by section name
  std::uint64_t seed = 1;  ///< each policy's generator is seeded from it and the policy's name
  TrainingSchedule schedule;  ///< [training] episodes and exploration
  LearningParams learning;    ///< [training] alpha and gamma
  MissionSettings mission;    ///< [mission]
  /// Rounds mode with residual priorities: residual fraction -> priority ([nodes] priority_thresholds).
  PriorityThresholds priority_thresholds;
  /// Rounds mode: each node's battery capacity, to make a reported residual energy a fraction.
  std::vector<double> node_capacity_j;
};

}  // namespace uavsim
