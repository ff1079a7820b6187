#pragma once
// One UAV's episode in a fleet (uavsim's extension: [fleet] uavs > 1). Each UAV runs this loop in its own
// SimGrid actor, at the same time as the others, over one ClaimBoard: while it sees nodes waiting, its
// policy picks one from its view (the nodes others claimed are, for it, served), it claims it, its world
// flies there and hovers (collecting over the shared medium what the board still lets it claim), and the
// node leaves the pool. The loop is the single UAV's (episode.hpp) with the board in place of the state's
// own bookkeeping; with one UAV and no partition it makes the same decisions and records.
//
// The fleet's revenue is eq. 5 per UAV step, the waiting term over every node of the pool still waiting
// when the UAV sets off (claimed by another UAV or not), less the nodes the step serves:
//
//   R = w1 sum_{j in S} sp_j - w2 (sum_{i in pool, i not in S} sp_i) t_s - w3 E
//
// with S the step's served set (the node, if its upload completed, and those collected in range), t_s and E
// the UAV's own. A learner learns from its own transitions: from its view at departure, through the step's
// revenue, to its view when it decides again (others' claims in between are part of what it meets).

#include <vector>

#include "uavsim/model/decision_problem.hpp"
#include "uavsim/policy/policy.hpp"
#include "uavsim/run/claim_board.hpp"
#include "uavsim/run/recorder.hpp"
#include "uavsim/run/world.hpp"

namespace uavsim {

/// What one UAV did in one episode of a fleet. Reused from episode to episode.
struct FleetEpisodeResult {
  EpisodeTotals totals;         ///< its steps: revenue, return, energy, distance, duration, failures, swaps
  std::vector<int> order;       ///< 0-based nodes it visited, in order
  std::vector<LegRecord> legs;  ///< filled only when asked for; times from the episode's start
  int collected_in_range = 0;   ///< nodes it collected over the shared medium
  State state;  ///< the loop's storage (reused, so that steps do not allocate)
  State next;   ///< the loop's other state
  bool cut_short = false;  ///< ended before its end by a stop request (stop_request.hpp): not to be recorded
};

/// UAV `uav` (0-based) of a fleet flies one episode: `problem` is its own (location 0 is its base), the
/// episode started at `world`'s `episode_start_s`, and every step is claimed on and finished in `board`.
/// Throws InputError if the policy picks a node it does not see waiting.
void run_fleet_episode(const DecisionProblem& problem, double gamma, int uav, ClaimBoard& board, Policy& policy,
                       World& world, const EpisodeContext& context, double episode_start_s, bool record_legs,
                       FleetEpisodeResult& out);

}  // namespace uavsim
