#pragma once
// A fleet in SimGrid ([fleet] uavs = K > 1): K UAV actors, each with its own host, SimulatedWorld (its own
// battery), decision problem (its own base), policy instances and records, over the one set of SensorNode
// actors and one ClaimBoard. Each actor runs run_fleet_episode() (run/fleet_episode.hpp): simulated time
// decides which UAV is free first and claims its next node. Every episode starts for all at one instant
// (a SimGrid barrier), from the scenario's initial state (nodes and faults reset once, by the first UAV;
// every battery full), and the next starts when the last UAV has finished. The scenario's policies run in
// turn, each trained (learners, each UAV from its own transitions) and then evaluated by the whole fleet.
//
// What a fleet records, per policy: episodes.csv rows per UAV per episode, and one evaluation over all
// UAVs (the legs of every UAV with its number, the fleet's totals, every node's delay from the mission's
// start, the makespan: when the last service ended) with each UAV's own totals (PolicyRecord::uavs).

#include <simgrid/forward.h>

#include <cstdint>
#include <exception>
#include <memory>
#include <vector>

#include "uavsim/model/decision_problem.hpp"
#include "uavsim/run/claim_board.hpp"
#include "uavsim/run/fleet_episode.hpp"
#include "uavsim/run/mission.hpp"
#include "uavsim/run/training.hpp"
#include "uavsim/scenario/scenario.hpp"
#include "uavsim/sim/co_channel_medium.hpp"
#include "uavsim/sim/fault_injector.hpp"
#include "uavsim/sim/sensor_node.hpp"
#include "uavsim/sim/simulated_world.hpp"

namespace uavsim {

/// Which UAV may serve each node: the partition mode's split of `scenario` (every UAV's base from
/// Scenario::base_of), or empty in the shared mode.
std::vector<int> fleet_owners(const Scenario& scenario);

/// K UAV actors over one claim board, running a scenario's policies.
class Fleet {
 public:
  /// UAV k flies from `hosts[k]` with `problems[k]` (its base as the start) and `runs[k]` (the scenario's
  /// policies, in order, built on that problem; runs[0]'s records are the fleet's). `nodes` are the node
  /// actors (started by the caller), `radios` their links (for the shared medium), `faults` the injector
  /// if any (started by the caller; reset with every episode). All must outlive the run.
  Fleet(const Scenario& scenario, std::vector<const DecisionProblem*> problems, std::vector<simgrid::s4u::Host*> hosts,
        std::vector<SensorNode*> nodes, std::vector<simgrid::s4u::Link*> radios, FaultInjector* faults,
        std::vector<std::vector<PolicyRun>*> runs, TrainingMonitor* monitor);
  ~Fleet();
  Fleet(const Fleet&) = delete;
  Fleet& operator=(const Fleet&) = delete;

  /// Creates the K actors ("uav-1" .. "uav-K"; non-daemons).
  void start();
  /// After the run: rethrows what a UAV's mission threw, or throws std::runtime_error if the simulation ended
  /// before every UAV finished (a deadlock).
  void check_finished() const;

 private:
  // Between episodes every UAV waits at the barrier, and one of them, the coordinator, does the fleet's
  // shared work (the nodes' and faults' reset, the records) before the next barrier lets all go on.
  static constexpr std::size_t kCoordinator = 0;
  static bool coordinates(int uav) { return uav == static_cast<int>(kCoordinator); }

  void mission(int uav);
  // The next episode, after the barrier and the coordinator's reset; false once stopped.
  bool begin_episode(int uav);
  // Whether a UAV's episode just flown was cut short by a stop request (after the barrier that ends it).
  bool cut_short() const;
  // Policy `policy` on UAV `uav`: its training, then the fleet's evaluation.
  void run_policy(int uav, std::size_t policy);
  bool start_policy(int uav, PolicyRecord& record);  // false: stopped before it starts
  void train_policy(int uav, PolicyRun& run, PolicyRecord& record);
  void evaluate_policy(int uav, std::size_t policy, PolicyRun& run, PolicyRecord& record);
  // The coordinator's part: an episode's records (every UAV's row), the evaluation's (the legs merged).
  void record_training_episode(PolicyRecord& record, const EpisodeContext& context, int episodes);
  void record_evaluation(std::size_t policy, PolicyRecord& record);  // each UAV's info from its policy

  const Scenario& scenario_;
  std::vector<const DecisionProblem*> problems_;
  std::vector<simgrid::s4u::Host*> hosts_;
  std::vector<SensorNode*> nodes_;
  std::vector<std::unique_ptr<SimulatedWorld>> worlds_;
  std::unique_ptr<CoChannelMedium> co_channel_;  // [radio] channels >= 1: the uploads' interference
  FaultInjector* faults_;
  std::vector<std::vector<PolicyRun>*> runs_;
  TrainingMonitor* monitor_;
  std::vector<int> owners_;
  ClaimBoard board_;
  std::uint64_t visits_ = 0;  // one visit counter for every world
  simgrid::s4u::BarrierPtr barrier_;
  std::vector<FleetEpisodeResult> results_;  // each UAV's current episode
  double episode_start_s_ = 0.0;
  bool stop_ = false;  // set by the coordinator between episodes: the monitor asked to stop
  std::vector<std::exception_ptr> failures_;
  std::vector<bool> finished_;
};

}  // namespace uavsim
