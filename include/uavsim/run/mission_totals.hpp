#pragma once
// The rounds mode's totals over a policy's rounds, computed once from its PolicyRecord for every output
// that reports them (summary.json's mission_totals, the stdout table).

#include <cmath>
#include <vector>

#include "uavsim/model/decision_problem.hpp"
#include "uavsim/run/recorder.hpp"

namespace uavsim {

/// The rounds mode's totals over every round, with the keys of an evaluation where they mean the same:
/// sums of revenue, return, energy, distance and duration (flights home included), each node's mean
/// service delay over the rounds it was served in, mean delays by planned priority, and the age of
/// information averaged over every node of every round.
struct MissionTotals {
  double revenue = 0.0;            ///< sum of the rounds' revenue
  double discounted_return = 0.0;  ///< sum of the rounds' discounted returns
  double energy_j = 0.0;           ///< the UAV's, flights home included
  double distance_m = 0.0;         ///< flown, flights home included
  double duration_s = 0.0;         ///< the rounds' durations, flights home included
  double collected_bytes = 0.0;    ///< uploaded over the mission
  double lost_bytes = 0.0;         ///< lost over the mission (overflow, dead nodes' buffers)
  int served = 0;                  ///< visits that collected
  int failures = 0;                ///< failed visits
  int battery_swaps = 0;           ///< returns to the base to swap the UAV's battery
  int nodes_alive = 0;             ///< at the mission's end
  double age_sum_s = 0.0;          ///< sum of every node's age of information at every round's end
  int age_count = 0;               ///< the terms of age_sum_s
  std::vector<double> delay_sum_s;  ///< per node: sum of its service delays over the rounds it was served in
  std::vector<int> delay_count;     ///< per node: the rounds it was served in
  double class_sum_s[kMaxPriority + 1] = {};  ///< per planned priority 1..4: sum of the service delays
  int class_count[kMaxPriority + 1] = {};     ///< per planned priority 1..4: the services

  /// The totals of `record`'s rounds, for a scenario of `node_count` nodes.
  MissionTotals(const PolicyRecord& record, int node_count) : delay_sum_s(node_count, 0.0), delay_count(node_count, 0) {
    for (const RoundRecord& r : record.rounds) {
      revenue += r.totals.revenue;
      discounted_return += r.totals.discounted_return;
      energy_j += r.energy_j();
      distance_m += r.distance_m();
      duration_s += r.duration_s();
      served += r.served();
      failures += r.totals.failures;
      battery_swaps += r.totals.battery_swaps;
      collected_bytes += r.collected_bytes;
      lost_bytes += r.lost_bytes;
      for (double a : r.age_of_information_s) age_sum_s += a;
      age_count += static_cast<int>(r.age_of_information_s.size());
      for (int i = 0; i < node_count && i < static_cast<int>(r.service_delay_s.size()); ++i) {
        if (std::isnan(r.service_delay_s[i])) continue;
        delay_sum_s[i] += r.service_delay_s[i];
        ++delay_count[i];
        const int p = r.planned_priority[i];
        if (p >= 1 && p <= kMaxPriority) {
          class_sum_s[p] += r.service_delay_s[i];
          ++class_count[p];
        }
      }
    }
    for (const NodeReading& n : record.nodes_at_end) nodes_alive += n.alive;
  }

  /// Mean age of information over every node of every round (0 without rounds).
  double mean_age_of_information_s() const { return age_count > 0 ? age_sum_s / age_count : 0.0; }
};

}  // namespace uavsim
