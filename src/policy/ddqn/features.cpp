#include "uavsim/policy/ddqn/features.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace uavsim {

DdqnFeatures::DdqnFeatures(const DecisionProblem& problem, double gamma)
    : problem_(problem), horizon_(gamma < 1.0 ? 3.0 / (1.0 - gamma) : 1e9) {
  const int n = problem.node_count();
  // The bounding box of the nodes and the start; never thinner than a metre, so that a line of nodes
  // still has an area.
  Position low = problem.position_of(0);
  Position high = low;
  for (int location = 1; location <= n; ++location) {
    low = low.cwiseMin(problem.position_of(location));
    high = high.cwiseMax(problem.position_of(location));
  }
  const double area_m2 = std::max(high.x() - low.x(), 1.0) * std::max(high.y() - low.y(), 1.0);
  spacing_m_ = std::sqrt(area_m2 / n);
  side_m_ = std::sqrt(area_m2);
  time_scale_s_ = spacing_m_ / problem.speed_mps();

  neighbours_ = std::min(kNeighbours, n - 1);
  neighbour_.resize(static_cast<std::size_t>(n) * neighbours_);
  neighbour_m_.resize(neighbour_.size());
  close_weight_.resize(neighbour_.size());
  around_weight_.resize(neighbour_.size());
  std::vector<int> others;
  for (int i = 0; i < n; ++i) {
    others.resize(n);
    std::iota(others.begin(), others.end(), 0);
    others.erase(others.begin() + i);
    const auto closer = [&](int a, int b) {
      const double da = problem.distance_m(i + 1, a);
      const double db = problem.distance_m(i + 1, b);
      return da < db || (da == db && a < b);
    };
    std::partial_sort(others.begin(), others.begin() + neighbours_, others.end(), closer);
    for (int k = 0; k < neighbours_; ++k) {
      neighbour_[static_cast<std::size_t>(i) * neighbours_ + k] = others[k];
      const double d_m = problem.distance_m(i + 1, others[k]);
      neighbour_m_[static_cast<std::size_t>(i) * neighbours_ + k] = d_m;
      close_weight_[static_cast<std::size_t>(i) * neighbours_ + k] = std::exp(-2.0 * d_m / spacing_m_);
      around_weight_[static_cast<std::size_t>(i) * neighbours_ + k] = std::exp(-d_m / spacing_m_);
    }
  }
}

double DdqnFeatures::reward_scale(const State& state) const {
  const RevenueWeights& w = problem_.weights();
  return std::abs(w.w2) * state.priority_sum * time_scale_s_ +
         std::abs(w.w3) * problem_.flight_power_w() * time_scale_s_ + kMaxPriority * std::abs(w.w1) + 1e-9;
}

double DdqnFeatures::compute(const State& state, std::vector<int>& nodes, std::vector<float>& node_features,
                             std::vector<float>& state_features) const {
  nodes.clear();
  for_each_waiting(state, [&](int node) { nodes.push_back(node); });
  const int waiting = static_cast<int>(nodes.size());
  node_features.resize(static_cast<std::size_t>(waiting) * kNodeFeatures);
  state_features.resize(kStateFeatures);
  const double scale = reward_scale(state);
  if (waiting == 0) {
    std::fill(state_features.begin(), state_features.end(), 0.0f);
    return scale;
  }

  const Position& uav = problem_.position_of(state.location);
  Position centre{0.0, 0.0};
  int top_priority = 0;
  int nearest = nodes.front();
  for (int node : nodes) {
    centre += state.priority[node] * problem_.node(node).position_m;
    top_priority += state.priority[node] == kMaxPriority;
    if (problem_.distance_m(state.location, node) < problem_.distance_m(state.location, nearest)) nearest = node;
  }
  centre /= state.priority_sum;
  const double nearest_m = problem_.distance_m(state.location, nearest);

  for (int row = 0; row < waiting; ++row) {
    const int i = nodes[row];
    float* f = node_features.data() + static_cast<std::size_t>(row) * kNodeFeatures;
    const Position& at = problem_.node(i).position_m;
    const double d_m = problem_.distance_m(state.location, i);
    const StepOutcome step = problem_.step(state, i);
    double nearest_neighbour_m = 4.0 * spacing_m_;
    double close = 0.0;
    double around = 0.0;
    const std::size_t row_k = static_cast<std::size_t>(i) * neighbours_;
    for (int k = 0; k < neighbours_; ++k) {
      const int j = neighbour_[row_k + k];
      if (!DecisionProblem::is_waiting(state, j)) continue;
      nearest_neighbour_m = std::min(nearest_neighbour_m, neighbour_m_[row_k + k]);
      close += state.priority[j] * close_weight_[row_k + k];
      around += state.priority[j] * around_weight_[row_k + k];
    }
    f[0] = static_cast<float>(d_m / spacing_m_);
    f[1] = static_cast<float>(state.priority[i] / 4.0);
    f[2] = static_cast<float>(step.revenue / scale);
    f[3] = static_cast<float>(step.leg.hover_s / time_scale_s_);
    f[4] = static_cast<float>(d_m > 0.0 ? (at.x() - uav.x()) / d_m : 0.0);
    f[5] = static_cast<float>(d_m > 0.0 ? (at.y() - uav.y()) / d_m : 0.0);
    f[6] = static_cast<float>(distance_m(at, centre) / side_m_);
    f[7] = static_cast<float>(nearest_neighbour_m / spacing_m_);
    f[8] = static_cast<float>(close / 4.0);
    f[9] = static_cast<float>(around / 4.0);
    f[10] = i == nearest ? 1.0f : 0.0f;
    f[11] = static_cast<float>(nearest_m > 0.0 ? std::min(d_m / nearest_m - 1.0, 10.0) : (d_m > 0.0 ? 10.0 : 0.0));
  }
  state_features[0] = static_cast<float>(static_cast<double>(waiting) / problem_.node_count());
  state_features[1] = static_cast<float>(state.priority_sum / (4.0 * waiting));
  state_features[2] = static_cast<float>(std::min<double>(waiting, horizon_) / horizon_);
  state_features[3] = static_cast<float>(distance_m(uav, centre) / side_m_);
  state_features[4] = static_cast<float>(std::min(distance_m(uav, centre) / spacing_m_, horizon_) / horizon_);
  state_features[5] = static_cast<float>(static_cast<double>(top_priority) / waiting);
  return scale;
}

void DdqnFeatures::to_view(int view, std::vector<float>& node_features) {
  if (view == 0) return;
  for (std::size_t row = 0; row + kNodeFeatures <= node_features.size(); row += kNodeFeatures) {
    float& x = node_features[row + 4];
    float& y = node_features[row + 5];
    if ((view & 1) != 0) std::swap(x, y);
    if ((view & 2) != 0) x = -x;
    if ((view & 4) != 0) y = -y;
  }
}

}  // namespace uavsim
