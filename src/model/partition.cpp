// The partition mode's splits (partition.hpp has what they are): sectors by angle, balanced k-means, and the
// greedy matching of parts to UAVs.

#include "uavsim/model/partition.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace uavsim {

namespace {

void check(const std::vector<Position>& nodes_m, const std::vector<Position>& bases_m) {
  if (bases_m.empty() || bases_m.size() > nodes_m.size()) {
    throw std::invalid_argument("a partition needs 1 to " + std::to_string(nodes_m.size()) + " parts, not " +
                                std::to_string(bases_m.size()));
  }
}

/// Part k of K holds floor(n / K) nodes, and one more for the first n mod K parts.
int part_size(int n, int parts, int k) { return n / parts + (k < n % parts ? 1 : 0); }

std::vector<Position> centroids(const std::vector<Position>& nodes_m, const std::vector<int>& part, int parts) {
  std::vector<Position> c(parts, Position::Zero());
  std::vector<int> count(parts, 0);
  for (std::size_t i = 0; i < nodes_m.size(); ++i) {
    c[part[i]] += nodes_m[i];
    ++count[part[i]];
  }
  for (int k = 0; k < parts; ++k) {
    if (count[k] > 0) c[k] /= count[k];
  }
  return c;
}

/// Which UAV gets each part: the closest base and centroid first (ties: lowest UAV, then lowest part).
std::vector<int> match_parts(const std::vector<Position>& bases_m, const std::vector<Position>& centroids_m) {
  const int k = static_cast<int>(bases_m.size());
  std::vector<int> uav_of_part(k, -1);
  std::vector<bool> uav_taken(k, false);
  for (int round = 0; round < k; ++round) {
    double best_m = std::numeric_limits<double>::infinity();
    int best_uav = -1, best_part = -1;
    for (int u = 0; u < k; ++u) {
      if (uav_taken[u]) continue;
      for (int p = 0; p < k; ++p) {
        if (uav_of_part[p] >= 0) continue;
        const double d_m = distance_m(bases_m[u], centroids_m[p]);
        if (d_m < best_m) {
          best_m = d_m;
          best_uav = u;
          best_part = p;
        }
      }
    }
    uav_taken[best_uav] = true;
    uav_of_part[best_part] = best_uav;
  }
  return uav_of_part;
}

std::vector<int> to_uavs(const std::vector<Position>& nodes_m, const std::vector<Position>& bases_m,
                         const std::vector<int>& part) {
  const int k = static_cast<int>(bases_m.size());
  const std::vector<int> uav_of_part = match_parts(bases_m, centroids(nodes_m, part, k));
  std::vector<int> uav(part.size());
  for (std::size_t i = 0; i < part.size(); ++i) uav[i] = uav_of_part[part[i]];
  return uav;
}

/// Equal-count runs of nodes by angle around the bases' centre, the first starting `offset` nodes after the
/// widest gap: the part (in run order) of each node.
std::vector<int> sector_parts(const std::vector<Position>& nodes_m, const std::vector<Position>& bases_m, int offset = 0) {
  const int n = static_cast<int>(nodes_m.size());
  const int k = static_cast<int>(bases_m.size());
  Position centre = Position::Zero();
  for (const Position& b : bases_m) centre += b;
  centre /= k;
  std::vector<double> angle(n), radius(n);
  for (int i = 0; i < n; ++i) {
    const Position d = nodes_m[i] - centre;
    angle[i] = std::atan2(d.y(), d.x());
    if (angle[i] < 0.0) angle[i] += 2.0 * std::numbers::pi;
    radius[i] = d.norm();
  }
  std::vector<int> sorted(n);
  std::iota(sorted.begin(), sorted.end(), 0);
  std::sort(sorted.begin(), sorted.end(), [&](int a, int b) {
    if (angle[a] != angle[b]) return angle[a] < angle[b];
    if (radius[a] != radius[b]) return radius[a] < radius[b];
    return a < b;
  });
  // Start after the largest gap between neighbours in angle (the wrap-around gap included).
  int start = 0;
  double widest = angle[sorted[0]] + 2.0 * std::numbers::pi - angle[sorted[n - 1]];
  for (int j = 0; j + 1 < n; ++j) {
    const double gap = angle[sorted[j + 1]] - angle[sorted[j]];
    if (gap > widest) {
      widest = gap;
      start = j + 1;
    }
  }
  std::vector<int> part(n);
  int at = 0;
  for (int p = 0; p < k; ++p) {
    for (int c = 0; c < part_size(n, k, p); ++c, ++at) part[sorted[(start + offset + at) % n]] = p;
  }
  return part;
}

/// Exchanges of two nodes between parts, and moves of one from a part of ceil(n / K) to one of floor(n / K)
/// (the sizes stay balanced), each taken when it lowers the spread, until none does. The spread of a part is
/// Q - |S|^2 / m (S, Q: the sum and the sum of squares of its m positions), so each change costs O(1).
void local_search(const std::vector<Position>& nodes_m, std::vector<int>& part, int parts) {
  const int n = static_cast<int>(nodes_m.size());
  std::vector<Position> sum(parts, Position::Zero());
  std::vector<double> squares(parts, 0.0);
  std::vector<int> size(parts, 0);
  for (int i = 0; i < n; ++i) {
    sum[part[i]] += nodes_m[i];
    squares[part[i]] += nodes_m[i].squaredNorm();
    ++size[part[i]];
  }
  auto spread = [](const Position& s, double q, int m) { return m == 0 ? 0.0 : q - s.squaredNorm() / m; };
  const int floor_size = n / parts;
  constexpr int kMaxPasses = 1000;
  for (int pass = 0; pass < kMaxPasses; ++pass) {
    bool improved = false;
    for (int i = 0; i < n; ++i) {
      const int a = part[i];
      const Position& xi = nodes_m[i];
      // Moves: from a part one larger than the smallest size to one of the smallest.
      for (int b = 0; b < parts && size[a] > floor_size; ++b) {
        if (b == a || size[b] != floor_size) continue;
        const double before = spread(sum[a], squares[a], size[a]) + spread(sum[b], squares[b], size[b]);
        const double after = spread(sum[a] - xi, squares[a] - xi.squaredNorm(), size[a] - 1) +
                             spread(sum[b] + xi, squares[b] + xi.squaredNorm(), size[b] + 1);
        if (after < before - 1e-9 * (1.0 + before)) {
          sum[a] -= xi, squares[a] -= xi.squaredNorm(), --size[a];
          sum[b] += xi, squares[b] += xi.squaredNorm(), ++size[b];
          part[i] = b;
          improved = true;
          break;
        }
      }
      if (part[i] != a) continue;
      for (int j = 0; j < n; ++j) {
        const int b = part[j];
        if (b == a) continue;
        const Position& xj = nodes_m[j];
        const double before = spread(sum[a], squares[a], size[a]) + spread(sum[b], squares[b], size[b]);
        const double dq = xj.squaredNorm() - xi.squaredNorm();
        const double after = spread(sum[a] - xi + xj, squares[a] + dq, size[a]) +
                             spread(sum[b] - xj + xi, squares[b] - dq, size[b]);
        if (after < before - 1e-9 * (1.0 + before)) {
          sum[a] += xj - xi, squares[a] += dq;
          sum[b] += xi - xj, squares[b] -= dq;
          std::swap(part[i], part[j]);
          improved = true;
          break;
        }
      }
    }
    if (!improved) break;
  }
}

/// Each node to its nearest centre with room, nodes in decreasing order of regret. At most n mod K parts
/// hold one more than floor(n / K): which ones, the assignment decides.
std::vector<int> balanced_assignment(const std::vector<Position>& nodes_m, const std::vector<Position>& centres_m) {
  const int n = static_cast<int>(nodes_m.size());
  const int k = static_cast<int>(centres_m.size());
  std::vector<double> regret(n);
  for (int i = 0; i < n; ++i) {
    double first = std::numeric_limits<double>::infinity(), second = first;
    for (const Position& c : centres_m) {
      const double d = distance_m(nodes_m[i], c);
      if (d < first) {
        second = first;
        first = d;
      } else if (d < second) {
        second = d;
      }
    }
    regret[i] = k > 1 ? second - first : 0.0;
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return regret[a] > regret[b]; });
  const int floor_size = n / k;
  int extras_left = n % k;
  std::vector<int> count(k, 0), part(n, -1);
  for (int i : order) {
    int best = -1;
    double best_m = std::numeric_limits<double>::infinity();
    for (int p = 0; p < k; ++p) {
      const bool full = count[p] > floor_size || (count[p] == floor_size && extras_left == 0);
      if (full) continue;
      const double d = distance_m(nodes_m[i], centres_m[p]);
      if (d < best_m) {
        best_m = d;
        best = p;
      }
    }
    if (count[best] == floor_size) --extras_left;
    ++count[best];
    part[i] = best;
  }
  return part;
}

}  // namespace

double partition_spread_m2(const std::vector<Position>& nodes_m, const std::vector<int>& part, int parts) {
  const std::vector<Position> c = centroids(nodes_m, part, parts);
  double sum = 0.0;
  for (std::size_t i = 0; i < nodes_m.size(); ++i) sum += (nodes_m[i] - c[part[i]]).squaredNorm();
  return sum;
}

std::vector<int> partition_sectors(const std::vector<Position>& nodes_m, const std::vector<Position>& bases_m) {
  check(nodes_m, bases_m);
  return to_uavs(nodes_m, bases_m, sector_parts(nodes_m, bases_m));
}

std::vector<int> partition_kmeans(const std::vector<Position>& nodes_m, const std::vector<Position>& bases_m) {
  check(nodes_m, bases_m);
  const int n = static_cast<int>(nodes_m.size());
  const int k = static_cast<int>(bases_m.size());
  // Several starts (the sectors, rotated by a fraction of a sector each), each refined by Lloyd's iterations
  // with the balanced assignment and then by the local search; the least spread wins (ties: the first).
  constexpr int kStarts = 8;
  constexpr int kMaxLloyd = 50;
  std::vector<int> best;
  double best_spread = std::numeric_limits<double>::infinity();
  const int starts = std::min(kStarts, n);
  for (int s = 0; s < starts; ++s) {
    std::vector<int> part = sector_parts(nodes_m, bases_m, s * n / (starts * k));
    for (int lloyd = 0; lloyd < kMaxLloyd; ++lloyd) {
      const std::vector<int> next = balanced_assignment(nodes_m, centroids(nodes_m, part, k));
      if (next == part) break;
      part = next;
    }
    local_search(nodes_m, part, k);
    const double spread = partition_spread_m2(nodes_m, part, k);
    if (spread < best_spread * (1.0 - 1e-12)) {
      best_spread = spread;
      best = part;
    }
  }
  return to_uavs(nodes_m, bases_m, best);
}

}  // namespace uavsim
