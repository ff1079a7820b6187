#pragma once
/// @file
/// The UAV base station as a SimGrid actor that any program can place on a host of its own platform: it
/// carries out a mission (by default, policies choosing the next node and learning) through a
/// SimulatedWorld over the SensorNode actors it is given, and tells an observer about every upload it
/// completes, so that the program's own actors can forward or process what the UAV collected.
/// uavsim's Simulation uses this same class; examples/embed/ shows it in a program of its own.

#include <simgrid/forward.h>

#include <exception>
#include <functional>
#include <memory>
#include <vector>

#include "uavsim/model/decision_problem.hpp"
#include "uavsim/policy/policy.hpp"
#include "uavsim/run/recorder.hpp"
#include "uavsim/run/training.hpp"
#include "uavsim/run/world.hpp"
#include "uavsim/sim/fault_injector.hpp"
#include "uavsim/sim/sensor_node.hpp"
#include "uavsim/sim/simulated_world.hpp"

namespace uavsim {

/// One upload the UAV completed, as it saw it.
struct Upload {
  int node = 0;           ///< 0-based index of the node served
  int from_location = 0;  ///< where the UAV flew from: 0 its start, i + 1 node i
  int episode = 0;        ///< 1-based count of the world's resets so far: each episode starts with one
  double end_s = 0.0;     ///< simulated time at the end of the upload, in seconds
  Visit visit;            ///< what the visit measured: flight, hover, energy, the node's report
};

/// The UAV's actor. Construct it, optionally set an upload observer, start() a mission before
/// simgrid::s4u::Engine::run(), and call check_finished() after it. The Uav, the problem, the nodes and
/// whatever the mission refers to must outlive the run.
class Uav {
 public:
  /// Called in the UAV's actor after each completed upload (not after a failed one: see Visit::failure). Whatever blocks in it delays the UAV (its
  /// next departure), so forward data with an asynchronous or detached put.
  using UploadObserver = std::function<void(const Upload&)>;
  /// What the UAV does, in its actor: it flies and collects through `world`.
  using Mission = std::function<void(World& world)>;

  /// The UAV on `host`, serving `nodes` (node i of `problem` is `nodes[i]`; their actors are started by
  /// the caller), meeting the outages of `faults` if not null (started by the caller; restarted with
  /// every episode). Throws InputError if the host is null or the node count differs from the problem's.
  Uav(simgrid::s4u::Host* host, const DecisionProblem& problem, std::vector<SensorNode*> nodes,
      FaultInjector* faults = nullptr);
  ~Uav();
  Uav(const Uav&) = delete;
  Uav& operator=(const Uav&) = delete;

  /// Sets the observer of uploads (replacing any previous one); call before the run.
  void set_upload_observer(UploadObserver observer) { observer_ = std::move(observer); }

  /// Creates the UAV's actor (named "uav", the one non-daemon actor uavsim needs) running `mission`. An
  /// exception thrown by the mission is caught in the actor (one escaping an actor aborts SimGrid) and
  /// rethrown by check_finished().
  void start(Mission mission);

  /// Creates the UAV's actor running one policy: train_and_evaluate() under `schedule` and discount
  /// `gamma`, recording into `record`.
  void start(Policy& policy, const TrainingSchedule& schedule, double gamma, PolicyRecord& record,
             TrainingMonitor* monitor = nullptr);

  /// Whether the mission returned normally.
  bool finished() const { return finished_; }

  /// After the run: rethrows what the mission threw, or throws std::runtime_error if the simulation ended
  /// before the mission did (a deadlock: every other actor blocked).
  void check_finished() const;

  /// The host the UAV flies from.
  simgrid::s4u::Host* host() const { return host_; }

  /// The world the UAV flies in (to give it the shared medium's links before the run).
  SimulatedWorld& world() { return world_; }

 private:
  class ObservedWorld;

  simgrid::s4u::Host* host_;
  const DecisionProblem& problem_;
  SimulatedWorld world_;
  std::unique_ptr<ObservedWorld> observed_;
  UploadObserver observer_;
  std::exception_ptr failure_;
  bool finished_ = false;
  bool started_ = false;
};

}  // namespace uavsim
