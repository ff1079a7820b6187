#pragma once
// Action values of a tabular learner: one row of n values per state key. Dense (one flat array over all
// (n + 1) * 5^n keys) while that fits in `dense_limit_bytes`, else only the visited states, hashed.
//
// The dense array is anonymous memory that the kernel zeroes on first touch (mmap): building a table
// costs no time, and only the pages of the rows visited take memory (a 6-node table reserves 5.25 MB and
// training on the paper's scenario touches a few hundred kB of it).

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace uavsim {

/// The action values of a tabular learner, dense or hashed by state key.
class QTable {
 public:
  static constexpr std::size_t kDefaultDenseLimitBytes = std::size_t{64} << 20;  ///< 64 MiB

  /// A table for keys in [0, state_count) with `action_count` values each, dense if it fits in `dense_limit_bytes`.
  QTable(std::uint64_t state_count, int action_count, std::size_t dense_limit_bytes = kDefaultDenseLimitBytes);

  /// The values of every action at `key`; a state seen for the first time starts at zeros.
  double* values(std::uint64_t key) {
    if (dense_) return dense_values_.data() + key * action_count_;
    auto [slot, inserted] = rows_.try_emplace(key, values_.size());
    if (inserted) values_.resize(values_.size() + action_count_, 0.0);
    return &values_[slot->second];
  }

  /// The values at `key`, or nullptr for a state never stored (all its values are zero).
  const double* find(std::uint64_t key) const {
    if (dense_) return dense_values_.data() + key * action_count_;
    auto slot = rows_.find(key);
    return slot == rows_.end() ? nullptr : &values_[slot->second];
  }

  int action_count() const { return action_count_; }  ///< values per row: the node count
  bool dense() const { return dense_; }  ///< whether every key has a row in one flat array
  /// States that have a row: all of them when dense, the visited ones when hashed.
  std::size_t stored_states() const { return dense_ ? dense_values_.size() / action_count_ : rows_.size(); }
  /// Approximate memory held, in bytes (dense: the address space reserved, which the kernel backs only
  /// where rows were touched).
  std::size_t memory_bytes() const;

 private:
  /// Doubles in pages that the kernel zeroes on first touch. Move-only.
  class ZeroPages {
   public:
    ZeroPages() = default;
    explicit ZeroPages(std::size_t count);
    ZeroPages(ZeroPages&& other) noexcept;
    ZeroPages& operator=(ZeroPages&& other) noexcept;
    ~ZeroPages();
    double* data() const { return data_; }
    std::size_t size() const { return count_; }

   private:
    double* data_ = nullptr;
    std::size_t count_ = 0;
  };

  int action_count_;
  bool dense_;
  ZeroPages dense_values_;                               // dense: row of key k at k * action_count_
  std::vector<double> values_;                           // hashed: the rows, back to back
  std::unordered_map<std::uint64_t, std::size_t> rows_;  // hashed: key -> offset into values_
};

}  // namespace uavsim
