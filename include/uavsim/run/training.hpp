#pragma once
// A policy's whole run: training episodes (learners only) under the epsilon schedule, then one
// evaluation round with exploration off and learning frozen.

#include <string>

#include "uavsim/run/episode.hpp"
#include "uavsim/run/epsilon_schedule.hpp"

namespace uavsim {

/// Watches training from outside the loop: a progress display, a request to stop (Ctrl-C). Called once
/// per episode, never per step.
class TrainingMonitor {
 public:
  virtual ~TrainingMonitor() = default;
  /// After each training episode of `policy`: `done` of `total` episodes.
  virtual void on_episode(const std::string& policy, int done, int total) {
    (void)policy;
    (void)done;
    (void)total;
  }
  /// Checked after each episode; true ends training there (PolicyRecord::interrupted is then set).
  virtual bool stop_requested() const { return false; }
};

/// How many training episodes, and the exploration over them.
struct TrainingSchedule {
  int episodes = 8000;      ///< training episodes (0: evaluate only)
  EpsilonSchedule epsilon;  ///< exploration over those episodes
};

/// The training episodes alone: `policy` (if it learns) in `world` under `schedule`; fills the record's
/// episodes and training fields. A monitor that requests a stop ends it after the current episode.
void train(const DecisionProblem& problem, double gamma, const TrainingSchedule& schedule, Policy& policy, World& world,
           PolicyRecord& record, TrainingMonitor* monitor = nullptr);

/// Trains `policy` in `training_world` (if it learns) and evaluates it in `evaluation_world`; fills
/// `record`. A monitor that requests a stop ends training after the current episode and skips the
/// evaluation.
void train_and_evaluate(const DecisionProblem& problem, double gamma, const TrainingSchedule& schedule, Policy& policy,
                        World& training_world, World& evaluation_world, PolicyRecord& record,
                        TrainingMonitor* monitor = nullptr);
/// Each node's service delay from the legs of a round (times from its start): the end of its own upload, for
/// the node visited and for the nodes collected in range; `delay_s` keeps what it held for the others.
void record_service_delays(const std::vector<LegRecord>& legs, std::vector<double>& delay_s);

/// Trains and evaluates in the same world.
void train_and_evaluate(const DecisionProblem& problem, double gamma, const TrainingSchedule& schedule, Policy& policy,
                        World& world, PolicyRecord& record, TrainingMonitor* monitor = nullptr);

}  // namespace uavsim
