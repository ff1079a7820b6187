#pragma once
// The rounds mode: the paper's system model, in which simulated time goes on. Each round starts at the
// base, serves every node the UAV still counts on in the order its policy picks, and ends with the flight
// home; the UAV then waits landed for `round_interval_s` and plans the next round with what it learned:
// the priority of each node it collected from comes from the residual energy the node reported
// (PriorityThresholds; the paper: "Each time the UAV collects data from a node, it learns the updated
// node's residual energy level and once all nodes are served, the new values are used ... in the next
// round"). It knows nothing else: a node it failed to collect from keeps its last priority, and after
// `drop_after_failures` failed visits in a row it is given up for dead. Learners go on learning (or are
// frozen) and explore at `mission.epsilon`; the state includes the priorities, so their tables cover
// priorities that change. With `replan_episodes` > 0, learners also train in the engine-free model
// (ModelWorld) from each round's planned state before flying it (Dyna-style planning: Sutton 1990):
// each new priority vector is a fresh region of the state space, which the rounds alone explore slowly.

#include "uavsim/model/decision_problem.hpp"
#include "uavsim/policy/policy.hpp"
#include "uavsim/run/recorder.hpp"
#include "uavsim/run/run_settings.hpp"
#include "uavsim/run/training.hpp"
#include "uavsim/run/world.hpp"

namespace uavsim {

/// Runs `settings.mission.rounds` rounds of `policy` in `world`, from a reset world, into `record.rounds`.
/// A monitor is told of each round as of an episode, and a stop request ends the mission after the current
/// round (record.interrupted). The mission also ends when the UAV has given up on every node.
void run_rounds(const RunSettings& settings, const DecisionProblem& problem, Policy& policy, World& world,
                PolicyRecord& record, TrainingMonitor* monitor = nullptr);

}  // namespace uavsim
