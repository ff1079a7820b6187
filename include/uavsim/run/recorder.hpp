#pragma once
// The one place metrics flow to: the training loop and the evaluation round fill a PolicyRecord per
// policy; the output writers read them. Nothing in the hot path allocates once the vectors are warm.

#include <cstdint>
#include <deque>
#include <span>
#include <string>
#include <vector>

#include "uavsim/model/geometry.hpp"

namespace uavsim {

/// One leg of an evaluation round. Times are seconds from the start of the round.
struct LegRecord {
  int leg = 0;            ///< 1-based
  int from_location = 0;  ///< 0: start, i + 1: node i
  int node = 0;           ///< 0-based node served
  Position to_m{0.0, 0.0};
  double depart_s = 0.0;
  double arrive_s = 0.0;
  double service_end_s = 0.0;  ///< end of the node's upload
  double distance_m = 0.0;
  double energy_j = 0.0;
  double revenue = 0.0;
  double reported_residual_j = 0.0;  ///< the node's residual energy in its report (NaN: none)
};

/// Totals of one episode.
struct EpisodeTotals {
  double revenue = 0.0;            ///< sum of R
  double discounted_return = 0.0;  ///< sum of gamma^k R_k
  double energy_j = 0.0;
  double distance_m = 0.0;
  double duration_s = 0.0;
  int decisions = 0;
};

/// One training episode: a row of episodes.csv.
struct EpisodeRow {
  int episode = 0;  ///< 1-based
  double epsilon = 0.0;
  EpisodeTotals totals;
  std::uint32_t order_begin = 0;  ///< where its service order starts in PolicyRecord::orders
  std::uint32_t order_size = 0;
};

/// The evaluation round: exploration off, learning frozen, from the scenario's initial state.
struct Evaluation {
  EpisodeTotals totals;
  std::vector<int> order;             ///< 0-based node indices in service order
  std::vector<LegRecord> legs;
  std::vector<double> service_delay_s;  ///< per node: departure to end of its upload (NaN: not served)
};

struct PolicyRecord {
  std::string policy;
  std::vector<EpisodeRow> episodes;
  std::vector<std::uint8_t> orders;  ///< the training episodes' service orders, back to back
  double training_wall_s = 0.0;
  std::uint64_t training_decisions = 0;
  bool interrupted = false;  ///< training was stopped before its last episode; no evaluation
  Evaluation evaluation;

  std::span<const std::uint8_t> order_of(const EpisodeRow& row) const {
    return {orders.data() + row.order_begin, row.order_size};
  }
};

class Recorder {
 public:
  /// Starts the record of a policy's run (runs keep the order in which they started). The reference
  /// stays valid while the Recorder lives.
  PolicyRecord& begin_policy(std::string policy) {
    records_.emplace_back();
    records_.back().policy = std::move(policy);
    return records_.back();
  }
  const std::deque<PolicyRecord>& policies() const { return records_; }

 private:
  std::deque<PolicyRecord> records_;
};

}  // namespace uavsim
