// The neighbourhoods of GILS-RVND (Silva, Subramanian, Vidal, Ochi, EJOR 221, 2012), valued in O(1) per
// move with the subsequence algebra of uavsim/plan/subsequence.hpp. With pre(p) = start (+) positions
// 0..p-1, suf(p) = positions p..n-1, v_p the node at position p alone and seg = positions i..i+L-1:
//
//   swap(i, j):      J = A( pre(i) (+) v_j (+) [i+1 .. j-1] (+) v_i (+) suf(j+1) )
//   2-opt(i, j):     J = A( pre(i) (+) reverse[i .. j] (+) suf(j+1) )
//   segment, j > i:  J = A( pre(i) (+) [i+L .. j+L-1] (+) seg (+) suf(j+L) )
//   segment, j < i:  J = A( pre(j) (+) seg (+) [j .. i-1] (+) suf(i+L) )
//
// The paper keeps the summaries of all O(n^2) subsequences and rebuilds them after each improvement. Here
// only the n + 1 prefixes and suffixes are kept: each scan visits j in the order in which a piece of the
// moved tour grows by one node ([i+1 .. j-1], reverse[i .. j], pre(i) (+) [i+L .. j+L-1] or
// [j .. i-1] (+) suf(i+L)), so that piece is extended by one join per move instead of being looked up.
// Same O(1) per move (two to four joins), O(n) memory, O(n) per update.

#include "uavsim/plan/neighbourhoods.hpp"

#include <algorithm>
#include <stdexcept>

namespace uavsim {

std::string_view neighbourhood_name(Neighbourhood neighbourhood) {
  switch (neighbourhood) {
    case Neighbourhood::swap:
      return "swap";
    case Neighbourhood::two_opt:
      return "2-opt";
    case Neighbourhood::reinsertion:
      return "reinsertion";
    case Neighbourhood::or_opt_2:
      return "or-opt-2";
    case Neighbourhood::or_opt_3:
      return "or-opt-3";
  }
  return "?";
}

namespace {

int segment_length(Neighbourhood neighbourhood) {
  switch (neighbourhood) {
    case Neighbourhood::reinsertion:
      return 1;
    case Neighbourhood::or_opt_2:
      return 2;
    case Neighbourhood::or_opt_3:
      return 3;
    default:
      return 0;
  }
}

// The positions a move changes, [first, last].
std::pair<int, int> changed_range(const Move& move) {
  const int length = segment_length(move.neighbourhood);
  if (length == 0) return {move.i, move.j};
  return move.j < move.i ? std::pair{move.j, move.i + length - 1} : std::pair{move.i, move.j + length - 1};
}

}  // namespace

void apply_move(std::vector<int>& order, const Move& move) {
  const int n = static_cast<int>(order.size());
  const int length = segment_length(move.neighbourhood);
  const bool valid =
      length == 0 ? 0 <= move.i && move.i < move.j && move.j < n
                  : 0 <= move.i && move.i + length <= n && 0 <= move.j && move.j + length <= n && move.i != move.j;
  if (!valid) {
    throw std::invalid_argument("apply_move: " + std::string(neighbourhood_name(move.neighbourhood)) + " (" +
                                std::to_string(move.i) + ", " + std::to_string(move.j) + ") on a tour of " +
                                std::to_string(n) + " nodes");
  }
  const auto at = [&](int p) { return order.begin() + p; };
  if (move.neighbourhood == Neighbourhood::swap) {
    std::swap(order[move.i], order[move.j]);
  } else if (move.neighbourhood == Neighbourhood::two_opt) {
    std::reverse(at(move.i), at(move.j + 1));
  } else if (move.j < move.i) {
    std::rotate(at(move.j), at(move.i), at(move.i + length));
  } else {
    std::rotate(at(move.i), at(move.i + length), at(move.j + length));
  }
}

TourNeighbourhoods::TourNeighbourhoods(const TourProblem& problem)
    : algebra_(problem), prefix_{SubsequenceAlgebra::start()}, suffix_{Subsequence{}} {}

void TourNeighbourhoods::set_order(std::span<const int> order) {
  const int n = algebra_.node_count();
  if (order.size() != static_cast<std::size_t>(n)) {
    throw std::invalid_argument("TourNeighbourhoods: a tour of " + std::to_string(order.size()) +
                                " nodes for a problem of " + std::to_string(n));
  }
  std::vector<bool> seen(static_cast<std::size_t>(n), false);
  for (const int node : order) {
    if (node < 0 || node >= n || seen[node]) {
      throw std::invalid_argument("TourNeighbourhoods: the tour is not a permutation of 0.." + std::to_string(n - 1) +
                                  " (node " + std::to_string(node) + ")");
    }
    seen[node] = true;
  }
  order_.assign(order.begin(), order.end());
  single_.resize(static_cast<std::size_t>(n));
  prefix_.resize(static_cast<std::size_t>(n) + 1);
  suffix_.resize(static_cast<std::size_t>(n) + 1);
  prefix_[0] = SubsequenceAlgebra::start();
  suffix_[n] = Subsequence{};
  update(0, n - 1);
}

void TourNeighbourhoods::apply(const Move& move) {
  apply_move(order_, move);
  const auto [first, last] = changed_range(move);
  update(first, last);
}

void TourNeighbourhoods::update(int first_changed, int last_changed) {
  const int n = algebra_.node_count();
  for (int p = first_changed; p <= last_changed; ++p) single_[p] = algebra_.single(order_[p]);
  for (int p = first_changed; p < n; ++p) prefix_[p + 1] = algebra_.join(prefix_[p], single_[p]);
  for (int p = last_changed; p >= 0; --p) suffix_[p] = algebra_.join(single_[p], suffix_[p + 1]);
}

// Inner loops use concat (no emptiness checks): prefix_[p] always holds the start, and every piece joined
// to it holds a node; only the last piece, a suffix, may be empty, which joined_a allows.
template <class Visit>
void TourNeighbourhoods::scan(Neighbourhood neighbourhood, Visit&& visit) const {
  const int n = algebra_.node_count();
  const SubsequenceAlgebra& g = algebra_;
  switch (neighbourhood) {
    case Neighbourhood::swap:
      for (int i = 0; i + 1 < n; ++i) {
        visit(Move{neighbourhood, i, i + 1},
              g.joined_a(g.concat(g.concat(prefix_[i], single_[i + 1]), single_[i]), suffix_[i + 2]));
        Subsequence middle = single_[i + 1];  // positions i+1 .. j-1
        for (int j = i + 2; j < n; ++j) {
          const Subsequence head = g.concat(g.concat(g.concat(prefix_[i], single_[j]), middle), single_[i]);
          visit(Move{neighbourhood, i, j}, g.joined_a(head, suffix_[j + 1]));
          middle = g.concat(middle, single_[j]);
        }
      }
      break;
    case Neighbourhood::two_opt:
      for (int i = 0; i + 1 < n; ++i) {
        Subsequence reversed = single_[i];  // positions j .. i, backwards
        for (int j = i + 1; j < n; ++j) {
          reversed = g.concat(single_[j], reversed);
          visit(Move{neighbourhood, i, j}, g.joined_a(g.concat(prefix_[i], reversed), suffix_[j + 1]));
        }
      }
      break;
    default:
      scan_segment(segment_length(neighbourhood), neighbourhood, visit);
      break;
  }
}

template <class Visit>
void TourNeighbourhoods::scan_segment(int length, Neighbourhood neighbourhood, Visit&& visit) const {
  const int n = algebra_.node_count();
  const SubsequenceAlgebra& g = algebra_;
  for (int i = 0; i + length <= n; ++i) {
    Subsequence segment = single_[i];
    for (int p = i + 1; p < i + length; ++p) segment = g.concat(segment, single_[p]);
    // Later: the nodes after the segment, up to position j + length - 1, move ahead of it. The start and
    // those nodes, pre(i) (+) [i+L .. j+L-1], grow by one node per j.
    if (i + length < n) {
      Subsequence ahead = g.concat(prefix_[i], single_[i + length]);
      for (int j = i + 1;; ++j) {
        visit(Move{neighbourhood, i, j}, g.joined_a(g.concat(ahead, segment), suffix_[j + length]));
        if (j + length >= n) break;
        ahead = g.concat(ahead, single_[j + length]);
      }
    }
    // Earlier: the nodes from position j to i - 1 move behind it. They and the rest of the tour,
    // [j .. i-1] (+) suf(i+L), grow by one node per j.
    if (i > 0) {
      Subsequence behind = suffix_[i + length].empty() ? single_[i - 1] : g.concat(single_[i - 1], suffix_[i + length]);
      for (int j = i - 1;; --j) {
        visit(Move{neighbourhood, i, j}, g.joined_a(g.concat(prefix_[j], segment), behind));
        if (j == 0) break;
        behind = g.concat(single_[j - 1], behind);
      }
    }
  }
}

std::optional<ValuedMove> TourNeighbourhoods::best_move(Neighbourhood neighbourhood) const {
  Move best{};
  double best_value = 0.0;
  bool found = false;
  scan(neighbourhood, [&](const Move& move, double value) {
    if (!found || value > best_value) {
      best = move;
      best_value = value;
      found = true;
    }
  });
  if (!found) return std::nullopt;
  return ValuedMove{best, best_value};
}

void TourNeighbourhoods::for_each_move(Neighbourhood neighbourhood,
                                       const std::function<void(const ValuedMove&)>& visit) const {
  scan(neighbourhood, [&](const Move& move, double value) { visit(ValuedMove{move, value}); });
}

}  // namespace uavsim
