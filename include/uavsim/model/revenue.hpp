#pragma once
// The revenue of one step (paper, eq. 5):
//
//   R = w1 * Omega_a - w2 * sum_{i != a} Omega_i * t_s - w3 * integral_0^t_s P dt
//
// a is the node served, Omega_i its priority-or-zero, t_s the time since the last service ended, and the
// integral the UAV's energy over that time. The paper's P(V) holds throughout t_s because it takes the
// service time as negligible; with uploads that take time, the integral is P(V) over the flight plus P(0)
// over the hover, which the caller passes as `energy_j`. Inline: every step of every episode computes it.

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
inline double revenue(const RevenueWeights& weights, int served_priority, int waiting_priority_sum, double elapsed_s,
                      double energy_j) {
  return weights.w1 * served_priority - weights.w2 * waiting_priority_sum * elapsed_s - weights.w3 * energy_j;
}

}  // namespace uavsim
