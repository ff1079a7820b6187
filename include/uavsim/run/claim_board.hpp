#pragma once
// A fleet's claim board: the one pool of nodes that K UAVs serve, and who is on what. A node is waiting,
// claimed by one UAV (it flies to it, or collects it over the shared medium), or done (served, or a failed
// visit, which drops it as a failed step does for one UAV). Each UAV decides from its own view of the
// board, a State in which a node waits only if it is waiting on the board and visible to that UAV: in the
// shared mode every waiting node, in the partition mode the waiting nodes of its own part. So every
// single-UAV policy works in a fleet unchanged, the nodes others claimed being, for it, served.
//
// Claims are exclusive: no two UAVs ever claim one node, and a node is done at most once (both checked).
// The board is plain data, with no notion of time: in the simulation each UAV is its own SimGrid actor and
// consults the board while it runs, so simulated time decides who claims first (and, at one instant,
// SimGrid's deterministic order of the actors).

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "uavsim/model/decision_problem.hpp"

namespace uavsim {

/// The pool of nodes a fleet serves, and each node's claim.
class ClaimBoard {
 public:
  /// A node's place on the board.
  enum class Status : std::uint8_t { waiting, claimed, done };

  /// Nodes with `priorities` (1..4) for `uavs` UAVs; `owner[i]` is the UAV that may serve node i (the
  /// partition mode), or empty: any UAV (the shared mode).
  ClaimBoard(std::vector<int> priorities, int uavs, std::vector<int> owner = {})
      : priority_(std::move(priorities)), owner_(std::move(owner)), uavs_(uavs) {
    if (!owner_.empty() && owner_.size() != priority_.size()) throw std::invalid_argument("one owner per node");
    reset();
  }

  /// Every node waiting again, no claim: the start of an episode.
  void reset() {
    status_.assign(priority_.size(), Status::waiting);
    claimant_.assign(priority_.size(), -1);
    pool_priority_sum_ = 0;
    for (int p : priority_) pool_priority_sum_ += p;
    done_ = 0;
  }

  int node_count() const { return static_cast<int>(priority_.size()); }  ///< n
  int uav_count() const { return uavs_; }  ///< K
  Status status(int node) const { return status_[node]; }  ///< where node `node` is
  int claimant(int node) const { return claimant_[node]; }  ///< who claimed it (-1: nobody yet)
  /// The UAV that may serve node `node`, or -1: any (the shared mode).
  int owner(int node) const { return owner_.empty() ? -1 : owner_[node]; }

  /// Whether UAV `uav` sees node `node` waiting: waiting on the board, and in its part if there are parts.
  bool visible(int uav, int node) const {
    return status_[node] == Status::waiting && (owner_.empty() || owner_[node] == uav);
  }
  /// Whether UAV `uav` has any node left to claim.
  bool any_visible(int uav) const {
    for (int i = 0; i < node_count(); ++i) {
      if (visible(uav, i)) return true;
    }
    return false;
  }

  /// UAV `uav`'s view: the state of `problem` (the UAV's own, whose location 0 is its base) with the UAV at
  /// `location`, `time_s` into the episode, and a node waiting iff visible() to it. Written into `out`.
  void view(const DecisionProblem& problem, int uav, int location, double time_s, State& out) const {
    scratch_.resize(priority_.size());
    for (int i = 0; i < node_count(); ++i) scratch_[i] = visible(uav, i) ? static_cast<std::uint8_t>(priority_[i]) : 0;
    problem.assign_state(scratch_, location, time_s, out);
  }

  /// UAV `uav` claims node `node`, which it must see waiting (a logic_error otherwise: a bug).
  void claim(int uav, int node) {
    if (!visible(uav, node)) {
      throw std::logic_error("uav-" + std::to_string(uav + 1) + " claimed node-" + std::to_string(node + 1) +
                             ", which it does not see waiting");
    }
    status_[node] = Status::claimed;
    claimant_[node] = uav;
  }
  /// Claims `node` for `uav` if it sees it waiting; says whether it did (the shared medium's uploads in range).
  bool try_claim(int uav, int node) {
    if (!visible(uav, node)) return false;
    claim(uav, node);
    return true;
  }
  /// The node `uav` claimed is done: served, or a failed visit. It leaves the pool.
  void finish(int uav, int node) {
    check_claimed(uav, node);
    status_[node] = Status::done;
    pool_priority_sum_ -= priority_[node];
    ++done_;
  }
  /// The node `uav` claimed waits again (its upload in range failed): any UAV that sees it may claim it.
  void release(int uav, int node) {
    check_claimed(uav, node);
    status_[node] = Status::waiting;
    claimant_[node] = -1;
  }

  /// Sum of the priorities of the nodes not done (waiting or claimed): the fleet's waiting term.
  int pool_priority_sum() const { return pool_priority_sum_; }
  /// Nodes done.
  int done_count() const { return done_; }

 private:
  void check_claimed(int uav, int node) const {
    if (status_[node] != Status::claimed || claimant_[node] != uav) {
      throw std::logic_error("uav-" + std::to_string(uav + 1) + " finished node-" + std::to_string(node + 1) +
                             ", which it had not claimed");
    }
  }

  std::vector<int> priority_;
  std::vector<int> owner_;
  int uavs_;
  std::vector<Status> status_;
  std::vector<int> claimant_;
  int pool_priority_sum_ = 0;
  int done_ = 0;
  mutable std::vector<std::uint8_t> scratch_;
};

}  // namespace uavsim
