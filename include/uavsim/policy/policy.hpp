#pragma once
// The interface every decision policy implements: the UAV asks choose() at each decision; learners also
// get learn() with each transition. Policies never print and never touch SimGrid: metrics flow out
// through the run's Recorder, and the same policy runs in the simulation and in the offline trainer.

#include <string>
#include <utility>
#include <vector>

#include "uavsim/model/decision_problem.hpp"
#include "uavsim/policy/learned_table.hpp"

namespace uavsim {

/// What a policy is told at the start of an episode.
struct EpisodeContext {
  int episode = 0;        ///< 1-based training episode; 0 for the evaluation round
  double epsilon = 0.0;   ///< exploration rate for this episode, in [0, 1]
  bool learning = false;  ///< whether learn() follows each choose() in this episode
  int max_decisions = 0;  ///< the episode ends after this many decisions even if nodes wait (0: it never is cut)
};

/// One step of experience: in `from`, serving node `action` earned `revenue` and led to `to`.
struct Transition {
  const State& from;  ///< the state before the step
  int action;  ///< the node served, 0-based
  double revenue;  ///< R of the step (eq. 5), from what the world measured
  const State& to;  ///< the state after it
  ServiceEnd end = ServiceEnd::served;  ///< whether the node's upload completed, or the visit failed
};

/// A decision policy: picks the next node to serve, and may learn from each step.
class Policy {
 public:
  virtual ~Policy() = default;

  /// Whether the policy learns from experience. Only learners run training episodes.
  virtual bool learns() const { return false; }

  /// Called before the first decision of every episode.
  virtual void begin_episode(const EpisodeContext& context) { (void)context; }

  /// The next node to serve: the index of a node waiting in `state` (never called in a terminal state).
  virtual int choose(const State& state) = 0;

  /// Called after each step of an episode in which context.learning is true.
  virtual void learn(const Transition& transition) { (void)transition; }

  /// Called after every step, learning or not, before learn(): what the step did (a planner replans
  /// after a failed visit).
  virtual void observe(const Transition& transition) { (void)transition; }

  /// Called after the last step of every episode.
  virtual void end_episode() {}

  /// What the policy has learned, for saving (--policy-out): its tables, each with the rows that are not all
  /// zeros. A policy that learns nothing worth keeping returns none.
  virtual std::vector<LearnedTable> learned() const { return {}; }

  /// Restores tables that learned() gave (--policy-in), by name; the caller has checked their rows against
  /// this policy's learned(): the widths, the keys below key_limit, the values finite. Rows not given keep
  /// their values.
  virtual void load_learned(const std::vector<LearnedTable>& tables) { (void)tables; }

  /// What the policy says of its run, as (key, value) text pairs, for summary.json's `policy_info`: which
  /// problem it solved, which model it served. Asked once, after the run. Most policies say nothing.
  virtual std::vector<std::pair<std::string, std::string>> info() const { return {}; }
};

}  // namespace uavsim
