// The tour problem's checks and its direct evaluator. The equations are those of
// uavsim/plan/tour_problem.hpp:
//
//   J(pi) = sum_k gamma^k R_k,   R_k = w1 sp_{v_k} - w2 t(u_k, v_k) S_{k+1} - w3 e(u_k, v_k),
//   S_{k+1} = sum_{j > k} sp_{v_j}.
//
// tour_return sums them in the plainest way, through eq. 5's own revenue(): it is the reference that the
// subsequence algebra and every move evaluation are tested against, so it shares no code with them.

#include "uavsim/plan/tour_problem.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "uavsim/common/text.hpp"

namespace uavsim {

namespace {

[[noreturn]] void bad(const std::string& field, const std::string& value, const std::string& problem) {
  throw std::invalid_argument("tour problem: " + field + " = " + value + ": " + problem);
}

void check_sizes(const TourProblem& problem) {
  const int n = problem.node_count;
  if (n < 0) bad("node_count", std::to_string(n), "must be >= 0");
  const auto legs = static_cast<std::size_t>(n + 1) * static_cast<std::size_t>(n);
  if (problem.priority.size() != static_cast<std::size_t>(n)) {
    bad("priority.size()", std::to_string(problem.priority.size()), "must be node_count = " + std::to_string(n));
  }
  if (problem.time_s.size() != legs) {
    bad("time_s.size()", std::to_string(problem.time_s.size()), "must be (n + 1) n = " + std::to_string(legs));
  }
  if (problem.energy_j.size() != legs) {
    bad("energy_j.size()", std::to_string(problem.energy_j.size()), "must be (n + 1) n = " + std::to_string(legs));
  }
}

}  // namespace

void check_tour_problem(const TourProblem& problem) {
  check_sizes(problem);
  for (std::size_t i = 0; i < problem.priority.size(); ++i) {
    const int sp = problem.priority[i];
    if (sp < 1 || sp > 4) bad("priority[" + std::to_string(i) + "]", std::to_string(sp), "must be in 1..4");
  }
  for (std::size_t i = 0; i < problem.time_s.size(); ++i) {
    if (!std::isfinite(problem.time_s[i]))
      bad("time_s[" + std::to_string(i) + "]", shortest_text(problem.time_s[i]), "must be finite");
    if (!std::isfinite(problem.energy_j[i])) {
      bad("energy_j[" + std::to_string(i) + "]", shortest_text(problem.energy_j[i]), "must be finite");
    }
  }
  const RevenueWeights& w = problem.weights;
  if (!std::isfinite(w.w1)) bad("weights.w1", shortest_text(w.w1), "must be finite");
  if (!std::isfinite(w.w2)) bad("weights.w2", shortest_text(w.w2), "must be finite");
  if (!std::isfinite(w.w3)) bad("weights.w3", shortest_text(w.w3), "must be finite");
  if (!(problem.gamma >= 0.0 && problem.gamma <= 1.0)) bad("gamma", shortest_text(problem.gamma), "must be in [0, 1]");
}

void check_tour_order(const TourProblem& problem, std::span<const int> order) {
  const int n = problem.node_count;
  if (order.size() != static_cast<std::size_t>(n)) {
    bad("order.size()", std::to_string(order.size()), "a tour serves every node once: must be " + std::to_string(n));
  }
  std::vector<bool> seen(static_cast<std::size_t>(n), false);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const int node = order[k];
    if (node < 0 || node >= n)
      bad("order[" + std::to_string(k) + "]", std::to_string(node), "must be in 0.." + std::to_string(n - 1));
    if (seen[node]) bad("order[" + std::to_string(k) + "]", std::to_string(node), "serves that node a second time");
    seen[node] = true;
  }
}

double tour_return(const TourProblem& problem, std::span<const int> order) {
  check_sizes(problem);
  check_tour_order(problem, order);
  int waiting_priority_sum = 0;
  for (const int node : order) waiting_priority_sum += problem.priority[node];
  double total = 0.0;
  double discount = 1.0;
  int from = 0;
  for (const int node : order) {
    const int sp = problem.priority[node];
    waiting_priority_sum -= sp;  // S_{k+1}: the nodes still waiting once this one is served
    total += discount * revenue(problem.weights, sp, waiting_priority_sum, problem.leg_time_s(from, node),
                                problem.leg_energy_j(from, node));
    discount *= problem.gamma;
    from = node + 1;
  }
  return total;
}

}  // namespace uavsim
