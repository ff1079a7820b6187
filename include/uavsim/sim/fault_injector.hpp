#pragma once
// Carries out a FaultPlan in the simulation (model/faults.hpp): a daemon actor on the UAV's host that, in
// every episode, turns nodes' hosts off and on, radio links down and up, and nodes silent and answering
// again, each at its time from the episode's start. SimGrid then does the rest: the actors of a host
// turned off die and their uploads fail, a transfer over a link turned off fails, a node that does not
// answer leaves the UAV's receive to time out.
//
// Outages may overlap: a host, link or node stays off while any outage holds it. Between episodes
// everything is switched back on, so each episode starts from the scenario's initial state. Nothing here
// runs when the plan is empty, and nothing allocates per episode.

#include <simgrid/forward.h>
#include <simgrid/s4u/Semaphore.hpp>

#include <cstdint>
#include <vector>

#include "uavsim/model/faults.hpp"
#include "uavsim/sim/sensor_node.hpp"

namespace uavsim {

/// The actor that switches hosts, links and nodes off and on as a FaultPlan says, in every episode.
class FaultInjector {
 public:
  /// The plan's outages on `nodes` (node i's link: every link of its route to `uav`). Does not start yet.
  FaultInjector(const FaultPlan& plan, const std::vector<SensorNode*>& nodes, simgrid::s4u::Host* uav);

  /// Starts the injector's actor on the UAV's host.
  void start();
  /// Ends the current episode's outages: every host, link and node back on.
  void end_episode();
  /// Starts a new episode now: outages from time 0 at once, the others when their time comes.
  void begin_episode();

 private:
  struct Event {
    double at_s;       // episode time
    FaultKind kind;
    int node;
    bool begins;       // the outage begins (true) or ends
  };

  void run();
  void apply(const Event& event);
  void switch_off(FaultKind kind, int node);
  void switch_on(FaultKind kind, int node);

  std::vector<Event> events_;  // by time, then in plan order
  std::vector<SensorNode*> nodes_;
  std::vector<simgrid::s4u::Link*> links_;  // every link on the route of a node with a link_down outage
  std::vector<std::vector<int>> routes_;     // per node: its route's links, as indices into links_
  simgrid::s4u::Host* uav_;
  // Outages holding each node (host off, silent) and each link down, counted so that overlaps nest.
  std::vector<int> off_count_;
  std::vector<int> silent_count_;
  std::vector<int> link_down_count_;         // per entry of links_
  double episode_start_s_ = 0.0;
  std::size_t next_event_ = 0;
  simgrid::s4u::SemaphorePtr wake_;  // a new episode began
};

}  // namespace uavsim
