#pragma once
// One scenario in SimGrid: the engine (one per process), the platform, the node actors, and the UAV
// actor, the one non-daemon actor, which runs every policy of the scenario in order through a
// SimulatedWorld. Network model CM02 without crosstraffic and without the TCP window bound by default
// (a dedicated radio link, so an upload takes exactly latency + bytes / rate); any SimGrid --cfg= given
// by the user wins. The scenario's [faults] are carried out by a FaultInjector (fault_injector.hpp). A
// scenario with [fleet] uavs > 1 flies a Fleet (fleet.hpp) instead of one Uav: K actors over one claim board.

#include <memory>
#include <string>
#include <vector>

#include "uavsim/model/decision_problem.hpp"
#include "uavsim/run/mission.hpp"
#include "uavsim/run/recorder.hpp"
#include "uavsim/run/training.hpp"
#include "uavsim/scenario/scenario.hpp"
#include "uavsim/sim/platform.hpp"
#include "uavsim/sim/sensor_node.hpp"

namespace uavsim {

/// A scenario in SimGrid: engine, platform, node actors and the UAV (a Uav), ready to run.
class Simulation {
 public:
  /// The --cfg= options that uavsim sets before the user's.
  static std::vector<std::string> default_simgrid_args();

  /// Creates the engine with uavsim's defaults then `simgrid_args` (--cfg=..., --log=...), the platform,
  /// and the scenario's policies. Throws InputError on a bad platform, SettingError on a bad policy option.
  Simulation(const Scenario& scenario, const std::vector<std::string>& simgrid_args);
  /// The same, flying even one UAV through the fleet's actors and claim board when `as_fleet` (the tests
  /// hold the fleet's loop at K = 1 to the single UAV's).
  Simulation(const Scenario& scenario, const std::vector<std::string>& simgrid_args, bool as_fleet);
  ~Simulation();

  /// The decision problem, with service times taken from the platform's routes (a fleet's first UAV's).
  const DecisionProblem& problem() const { return *problem_; }
  /// UAV `uav`'s decision problem (0-based; its base is its start): problem() for the first.
  const DecisionProblem& problem_of(int uav) const { return uav == 0 ? *problem_ : *fleet_problems_.at(uav - 1); }

  /// Runs every policy of the scenario in the simulation and returns what was recorded. Throws what a
  /// policy threw (InputError, SettingError), or std::runtime_error if the simulation deadlocked. Called
  /// again, it starts over with fresh policies and records (the previous ones are gone) and gives the
  /// same results, on a simulated clock that goes on.
  const Recorder& run(TrainingMonitor* monitor = nullptr);

  /// The scenario's policies, built and ready: load learned tables into them before run() (--policy-in),
  /// save them after (--policy-out). A fleet's first UAV's (the others' are its own).
  std::vector<PolicyRun>& policy_runs() { return runs_; }

 private:
  void make_runs();

  const Scenario scenario_;  // a copy: the policies and the world refer to it for the simulation's life
  const RunSettings run_settings_;  // what the runs take of it (run_settings()); the policies refer to it too
  std::unique_ptr<simgrid::s4u::Engine> engine_;
  FieldHosts hosts_;
  std::unique_ptr<DecisionProblem> problem_;
  std::vector<std::unique_ptr<SensorNode>> nodes_;
  Recorder recorder_;
  std::vector<PolicyRun> runs_;
  std::vector<std::unique_ptr<DecisionProblem>> fleet_problems_;  // UAVs 2..K: their bases as starts
  std::vector<std::vector<PolicyRun>> fleet_runs_;                 // UAVs 2..K: their own policies
  bool ran_ = false;  // run() has been called: the next one starts over
  bool as_fleet_ = false;  // fly through Fleet even with one UAV
};

}  // namespace uavsim
