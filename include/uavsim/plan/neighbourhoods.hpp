#pragma once
// The neighbourhoods of GILS-RVND's local search (Silva, Subramanian, Vidal, Ochi, EJOR 221, 2012) over a
// tour of a TourProblem, each move valued in O(1) by concatenating subsequences (uavsim/plan/subsequence.hpp).

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "uavsim/plan/subsequence.hpp"
#include "uavsim/plan/tour_problem.hpp"

namespace uavsim {

/// A neighbourhood of a tour; positions are 0..n-1 in the order of service.
enum class Neighbourhood : std::uint8_t {
  swap,         ///< exchange the nodes at positions i < j
  two_opt,      ///< reverse positions i..j, i < j
  reinsertion,  ///< move the node at position i so that it is served at position j != i
  or_opt_2,     ///< move positions i, i + 1 (in that order) so that they start at position j != i
  or_opt_3,     ///< move positions i..i + 2 (in that order) so that they start at position j != i
};

/// Every neighbourhood, in declaration order.
inline constexpr std::array<Neighbourhood, 5> kNeighbourhoods{Neighbourhood::swap, Neighbourhood::two_opt,
                                                              Neighbourhood::reinsertion, Neighbourhood::or_opt_2,
                                                              Neighbourhood::or_opt_3};

/// The name of `neighbourhood` ("swap", "2-opt", "reinsertion", "or-opt-2", "or-opt-3").
std::string_view neighbourhood_name(Neighbourhood neighbourhood);

/// One move of a neighbourhood; what i and j mean is the neighbourhood's (see Neighbourhood). For the
/// segment moves, j is where the segment starts in the tour after the move.
struct Move {
  Neighbourhood neighbourhood = Neighbourhood::swap;  ///< which kind of move
  int i = 0;  ///< the first position it touches (the segment's start, for the segment moves)
  int j = 0;  ///< the second (the segment's new start, for the segment moves)
};

/// A move and the return J of the tour it leads to.
struct ValuedMove {
  Move move;           ///< the move
  double value = 0.0;  ///< J after it
};

/// `order` after `move`, in place. The move must be valid for a tour of order.size() nodes.
void apply_move(std::vector<int>& order, const Move& move);

/// A tour of a TourProblem with the summaries of its prefixes (from the start) and suffixes, from which
/// every move of every neighbourhood is valued in O(1): O(n) memory, O(n) to update after a move.
class TourNeighbourhoods {
 public:
  /// For `problem`, which must pass check_tour_problem (not checked here) and outlive this object.
  explicit TourNeighbourhoods(const TourProblem& problem);

  /// Makes `order` (a permutation of 0..n-1; checked) the current tour. O(n).
  void set_order(std::span<const int> order);
  /// Applies `move` to the current tour and updates the summaries it changed. O(n).
  void apply(const Move& move);

  const std::vector<int>& order() const { return order_; }  ///< the current tour (empty before set_order)
  double value() const { return prefix_.back().a; }         ///< its J, from the concatenation of its nodes (0 if empty)
  const SubsequenceAlgebra& algebra() const { return algebra_; }  ///< the algebra it values moves with

  /// The move of `neighbourhood` with the highest value (the first such, in scan order), or none if the
  /// neighbourhood has no move on this tour (n too small). O(n^2) moves, each O(1).
  std::optional<ValuedMove> best_move(Neighbourhood neighbourhood) const;
  /// Calls `visit` with every move of `neighbourhood` and the J it leads to, in scan order (for tests).
  void for_each_move(Neighbourhood neighbourhood, const std::function<void(const ValuedMove&)>& visit) const;

 private:
  template <class Visit>
  void scan(Neighbourhood neighbourhood, Visit&& visit) const;
  template <class Visit>
  void scan_segment(int length, Neighbourhood neighbourhood, Visit&& visit) const;
  void update(int first_changed, int last_changed);

  SubsequenceAlgebra algebra_;
  std::vector<int> order_;
  std::vector<Subsequence> single_;  // single_[p]: the node at position p alone
  std::vector<Subsequence> prefix_;  // prefix_[p]: the start, then positions 0..p-1
  std::vector<Subsequence> suffix_;  // suffix_[p]: positions p..n-1 (suffix_[n] empty)
};

}  // namespace uavsim
