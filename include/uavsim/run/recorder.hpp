#pragma once
// The one place metrics flow to: the training loop and the evaluation round fill a PolicyRecord per
// policy; the output writers read them. Nothing in the hot path allocates once the vectors are warm.

#include <cstdint>
#include <deque>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "uavsim/common/huge_pages.hpp"
#include "uavsim/model/faults.hpp"
#include "uavsim/model/geometry.hpp"
#include "uavsim/run/training_engine.hpp"
#include "uavsim/run/world.hpp"

namespace uavsim {

/// One leg of an evaluation round. Times are seconds from the start of the round.
struct LegRecord {
  int leg = 0;            ///< 1-based
  int from_location = 0;  ///< 0: start, i + 1: node i
  int node = 0;           ///< 0-based node visited
  Position to_m{0.0, 0.0};  ///< where the leg ends, metres
  double depart_s = 0.0;  ///< departure from the previous location
  double arrive_s = 0.0;  ///< arrival over the node
  double service_end_s = 0.0;  ///< end of the node's upload, or when the UAV gave up on it
  double distance_m = 0.0;  ///< flown
  double energy_j = 0.0;  ///< the UAV's, over flight and hover
  double revenue = 0.0;  ///< R of the step, eq. 5
  double reported_residual_j = 0.0;  ///< the node's residual energy in its report (NaN: none)
  ServiceFailure failure = ServiceFailure::none;  ///< none: served; else why the UAV gave up (a failed step)
  int battery_swaps = 0;        ///< 1: the UAV first flew home to swap its battery (counted in the leg)
  double uploaded_bytes = 0.0;  ///< data the node uploaded
  double decision_wall_s = 0.0;  ///< wall-clock time the policy took to choose this node (not reproducible)
  int uav = 0;                   ///< which UAV of a fleet flew it (0-based; always 0 for one UAV)
  double target_end_s = 0.0;     ///< end of the node's own upload (service_end_s unless the UAV stayed for uploads in range)
  std::vector<RangeCollection> range;  ///< the shared medium: the nodes collected in range during the hover
  int upload_los = -1;  ///< the random channel: 1 if the node's upload had line of sight, 0 if not; -1: the mean
  double upload_start_s = 0.0;   ///< when the node's own upload started (arrive_s, or before it in flight)
  double upload_end_s = 0.0;     ///< when it ended (target_end_s, or before arrive_s if it ended in flight)
  double in_flight_bytes = 0.0;  ///< collection in flight: what it carried before the arrival
};

/// Totals of one episode.
struct EpisodeTotals {
  double revenue = 0.0;            ///< sum of R
  double discounted_return = 0.0;  ///< sum of gamma^k R_k
  double energy_j = 0.0;  ///< the UAV's energy
  double distance_m = 0.0;  ///< flown
  double duration_s = 0.0;  ///< flight plus hover over the episode
  int decisions = 0;  ///< nodes visited
  int failures = 0;  ///< failed steps: visits whose upload failed or timed out
  int battery_swaps = 0;  ///< returns to the base to swap the UAV's battery
};

/// One training episode: a row of episodes.csv.
struct EpisodeRow {
  int episode = 0;  ///< 1-based
  int uav = 0;      ///< which UAV of a fleet (0-based): a fleet has a row per UAV per episode
  double epsilon = 0.0;  ///< exploration rate of the episode
  EpisodeTotals totals;  ///< what the episode earned and cost
  std::uint32_t order_begin = 0;  ///< where its service order starts in PolicyRecord::orders
  std::uint32_t order_size = 0;  ///< nodes in it
};

/// The evaluation round: exploration off, learning frozen, from the scenario's initial state.
struct Evaluation {
  EpisodeTotals totals;  ///< what the round earned and cost
  std::vector<int> order;             ///< 0-based node indices in service order
  std::vector<LegRecord> legs;  ///< one per node visited, in order
  std::vector<double> service_delay_s;  ///< per node: departure to end of its upload (NaN: not served, or failed)
  /// The random channel: what the decision problem predicts for the order flown (every upload at its
  /// expected time, no faults), beside the realised totals; NaN otherwise.
  double predicted_revenue = std::numeric_limits<double>::quiet_NaN();
  double predicted_discounted_return = std::numeric_limits<double>::quiet_NaN();  ///< its sum of gamma^k R_k
};

/// One round of the rounds mode: from the base, every node the UAV still counts on, then home.
struct RoundRecord {
  int round = 0;         ///< 1-based
  double start_s = 0.0;  ///< from the start of the mission (the end of training)
  EpisodeTotals totals;  ///< the round's steps: revenue, return, energy, distance, duration, failures, swaps
  double home_energy_j = 0.0;    ///< the flight home that ends the round (not a step: no revenue)
  double home_distance_m = 0.0;  ///< its length
  double home_s = 0.0;           ///< its duration
  std::vector<int> order;             ///< 0-based nodes in service order
  std::vector<int> planned_priority;  ///< per node: the priority the round was planned with (0: given up)
  std::vector<LegRecord> legs;        ///< one per node visited; times from the round's start
  std::vector<double> service_delay_s;       ///< per node: round start to the end of its upload (NaN: not served)
  std::vector<double> age_of_information_s;  ///< per node at the round's end: since its data was last collected
  double collected_bytes = 0.0;  ///< uploaded in the round
  double lost_bytes = 0.0;       ///< lost in the round over all nodes (overflow, dead nodes' buffers)
  int nodes_alive = 0;           ///< at the round's end (ground truth)
  int nodes_given_up = 0;        ///< nodes the UAV no longer plans for (mission.drop_after_failures)

  double energy_j() const { return totals.energy_j + home_energy_j; }        ///< the round's, flight home included
  double distance_m() const { return totals.distance_m + home_distance_m; }  ///< the round's, flight home included
  double duration_s() const { return totals.duration_s + home_s; }           ///< the round's, flight home included
  int served() const { return totals.decisions - totals.failures; }          ///< visits that collected
  /// Mean of age_of_information_s over the nodes (0 without nodes).
  double mean_age_of_information_s() const {
    double sum_s = 0.0;
    for (double a : age_of_information_s) sum_s += a;
    return age_of_information_s.empty() ? 0.0 : sum_s / static_cast<double>(age_of_information_s.size());
  }
};

/// One UAV of a fleet in the evaluation round (the fleet's totals are the Evaluation's).
struct UavRecord {
  Position base_m{0.0, 0.0};  ///< where it starts
  EpisodeTotals totals;       ///< its own steps: revenue, return, energy, distance, duration, failures, swaps
  std::vector<int> order;     ///< 0-based nodes it visited, in order
  std::vector<int> part;      ///< the partition mode: the nodes it was given (0-based); empty when shared
  int collected_in_range = 0; ///< nodes it collected over the shared medium
  std::vector<std::pair<std::string, std::string>> info;  ///< its policy instance's info() (ils: its plans)
};

/// Everything recorded of one policy's run.
struct PolicyRecord {
  std::string policy;  ///< its name
  std::vector<EpisodeRow> episodes;  ///< one per training episode
  std::vector<std::uint8_t> orders;  ///< the training episodes' service orders, back to back
  TrainingEngine training_engine = TrainingEngine::simulation;  ///< where the training episodes ran
  double training_wall_s = 0.0;  ///< wall-clock time of training (the only field that is not reproducible)
  std::uint64_t training_decisions = 0;  ///< decisions over all training episodes
  bool interrupted = false;  ///< stopped (or never started) before its evaluation: episodes cut short, no evaluation
  Evaluation evaluation;  ///< the evaluation round (empty if interrupted, and in the rounds mode)
  std::vector<RoundRecord> rounds;  ///< the rounds mode's rounds, in order
  std::vector<NodeReading> nodes_at_end;  ///< every node at the end of the mission (the rounds mode), or of the evaluation (a fleet, the shared medium)
  std::vector<std::pair<std::string, std::string>> info;  ///< what the policy said of its run (Policy::info())
  std::vector<UavRecord> uavs;  ///< a fleet (fleet.uavs > 1): one per UAV; empty for one UAV
  double makespan_s = 0.0;      ///< a fleet: when the evaluation's last service ended, from its start

  /// The service order of a training episode, 0-based nodes.
  std::span<const std::uint8_t> order_of(const EpisodeRow& row) const {
    return {orders.data() + row.order_begin, row.order_size};
  }

  /// Room for `episodes` training episodes of at most `decisions_each` decisions, on huge pages
  /// (common/huge_pages.hpp): a long training writes its records without a page fault every 4 KiB.
  void reserve_training(std::size_t episode_count, std::size_t decisions_each) {
    reserve_on_huge_pages(episodes, episode_count);
    reserve_on_huge_pages(orders, episode_count * decisions_each);
  }

  /// Records training episode `episode` (1-based) of UAV `uav`: its totals, and its service order appended
  /// to `orders`. Returns its row.
  EpisodeRow& add_training_episode(int episode, int uav, double epsilon, const EpisodeTotals& totals,
                                   const std::vector<int>& order) {
    EpisodeRow& row = episodes.emplace_back();
    row.episode = episode;
    row.uav = uav;
    row.epsilon = epsilon;
    row.totals = totals;
    row.order_begin = static_cast<std::uint32_t>(orders.size());
    row.order_size = static_cast<std::uint32_t>(order.size());
    orders.insert(orders.end(), order.begin(), order.end());
    training_decisions += totals.decisions;
    return row;
  }
};

/// The records of a run's policies, in the order they ran.
class Recorder {
 public:
  /// Starts the record of a policy's run (runs keep the order in which they started). The reference
  /// stays valid while the Recorder lives.
  PolicyRecord& begin_policy(std::string policy) {
    records_.emplace_back();
    records_.back().policy = std::move(policy);
    return records_.back();
  }
  const std::deque<PolicyRecord>& policies() const { return records_; }  ///< every record, in order

 private:
  std::deque<PolicyRecord> records_;
};

}  // namespace uavsim
