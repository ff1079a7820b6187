// The revenue of one step (paper, eq. 5):
//
//   R = w1 * Omega_a - w2 * sum_{i != a} Omega_i * t_s - w3 * integral_0^t_s P dt
//
// a is the node served, Omega_i its priority-or-zero, t_s the time since the last service ended, and the
// integral the UAV's energy over that time. The paper's P(V) holds throughout t_s because it takes the
// service time as negligible; with uploads that take time, the integral is P(V) over the flight plus P(0)
// over the hover, which the caller passes as `energy_j`.

#include "uavsim/model/revenue.hpp"

namespace uavsim {

double revenue(const RevenueWeights& weights, int served_priority, int waiting_priority_sum, double elapsed_s,
               double energy_j) {
  return weights.w1 * served_priority - weights.w2 * waiting_priority_sum * elapsed_s - weights.w3 * energy_j;
}

}  // namespace uavsim
