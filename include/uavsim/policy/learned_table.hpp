#pragma once
// What a policy has learned, in a form that names none of its storage: named tables of rows, each row
// `width` values at a state key (State::key). The policy file (persistence/policy_file.hpp) saves and loads
// these through Policy::learned() and Policy::load_learned(), whatever the policy keeps inside: a hashed
// or dense Q-table, or anything a plugin keeps.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace uavsim {

/// One named table of what a policy learned.
struct LearnedTable {
  std::string name;             ///< as the policy file names it ("Q", "Q_A,Q_B")
  int width = 0;                ///< values in a row
  std::uint64_t key_limit = 0;  ///< every key is below it
  /// The rows that are not all zeros, in key order (a row not listed is zeros).
  std::vector<std::pair<std::uint64_t, std::vector<double>>> rows;
};

}  // namespace uavsim
