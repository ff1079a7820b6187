#pragma once
// The paper's revenue of one step (eq. 5); written out in src/model/revenue.cpp.

namespace uavsim {

/// The tuning weights of the revenue. Defaults: the paper's Table I.
struct RevenueWeights {
  double w1 = 30.0;   ///< reward per priority level of the node served
  double w2 = 7.5;    ///< penalty per second and per priority level of every node still waiting, 1/s
  double w3 = 0.1;    ///< penalty per joule the UAV spends in the step, 1/J
};

/// R = w1 * sp_a - w2 * (sum of the other waiting nodes' sp) * t_s - w3 * E_s.
/// `served_priority` is sp_a, `waiting_priority_sum` the sum over the other nodes (served ones count 0),
/// `elapsed_s` the time since the previous service ended, `energy_j` what the UAV spent in that time.
double revenue(const RevenueWeights& weights, int served_priority, int waiting_priority_sum, double elapsed_s,
               double energy_j);

}  // namespace uavsim
