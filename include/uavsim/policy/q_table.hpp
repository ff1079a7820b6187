#pragma once
// Values of a tabular learner: one row of `width` values per state key (the actions; double-q keeps both
// of its tables' actions side by side in one row, so that one look-up finds both). Dense (one flat array
// over all (n + 1) * 5^n keys) while that fits in `dense_limit_bytes`, else only the states stored, in a
// hash index (absl::flat_hash_map, open addressing) over rows kept back to back, with a small
// direct-mapped cache of the rows last found in front of it, inline: a learner looks up the row of each
// step's next state, and the map's look-up is out of line and several times as long (docs/performance.md).
//
// Memory that a process touches for the first time is expensive (a page fault per 4 KiB page: bench_model's
// BM_FirstTouch measures it), so a table is laid out to touch few pages: the dense array is anonymous
// memory that the kernel zeroes on first touch (building a table costs nothing, only the pages of rows
// visited take memory), and hashed rows are stored in visit order, a state's row next to the previous one.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "uavsim/policy/learned_table.hpp"

namespace uavsim {

/// The action values of a tabular learner, dense or hashed by state key.
class QTable {
 public:
  /// A row, by its offset into the table's storage: stable while the table lives (row pointers are not:
  /// storing a new state may move the rows).
  using Row = std::size_t;

  /// Dense only while the whole array is this small (a 3-node double-q table): dense rows scattered over
  /// the key space touch a page each, and from 4 nodes up a fresh process trains faster, in less memory,
  /// on the hashed table (measured: docs/performance.md).
  static constexpr std::size_t kDefaultDenseLimitBytes = std::size_t{64} << 10;

  /// A table for keys in [0, state_count) with `width` values each (all zero), dense if it fits in
  /// `dense_limit_bytes`.
  QTable(std::uint64_t state_count, int width, std::size_t dense_limit_bytes = kDefaultDenseLimitBytes);
  ~QTable();
  QTable(QTable&&) noexcept;             ///< moves the rows; the source is left empty
  QTable& operator=(QTable&&) noexcept;  ///< moves the rows; the source is left empty

  /// The row of `key`; a state seen for the first time is stored, with zeros.
  Row row(std::uint64_t key) {
    if (dense_) return key * width_;
    const RecentRow& recent = recent_[recent_slot(key)];
    return recent.key == key ? recent.row : hashed_row(key);
  }
  /// The values of a row.
  double* at(Row row) { return storage() + row; }
  /// The values of a row, read-only.
  const double* at(Row row) const { return storage() + row; }

  /// The values at `key`; a state seen for the first time starts at zeros.
  double* values(std::uint64_t key) { return at(row(key)); }
  /// The values at `key`, or nullptr for a state never stored (all its values are zero).
  const double* find(std::uint64_t key) const { return dense_ ? dense_values_.data() + key * width_ : hashed_find(key); }

  /// Calls `f(key, values)` for every stored row (every key when dense), in no particular order.
  void for_each_row(const std::function<void(std::uint64_t key, const double* values)>& f) const;

  /// This table as a LearnedTable called `name`: its rows that are not all zeros, in key order.
  LearnedTable learned(std::string name) const;
  /// Writes the rows of `table` (checked: their widths are width(), their keys below state_count()).
  void load(const LearnedTable& table);

  int width() const { return width_; }  ///< values per row
  std::uint64_t state_count() const { return state_count_; }  ///< keys are in [0, state_count())
  bool dense() const { return dense_; }  ///< whether every key has a row in one flat array
  /// States that have a row: all of them when dense, the stored ones when hashed.
  std::size_t stored_states() const;
  /// Memory held, in bytes (dense: the address space reserved, which the kernel backs only where rows
  /// were touched; hashed: rows, index slots and control bytes, and the cache of recent rows).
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
  struct HashIndex;  // in q_table.cpp: the hash map stays out of this header
  /// A slot of the cache in front of the hash index: a key and its row (kNoKey: empty).
  struct RecentRow {
    std::uint64_t key;
    Row row;
  };
  static constexpr std::uint64_t kNoKey = ~std::uint64_t{0};  // no key is all ones (keys < state_count)
  /// The cache starts with this many slots and doubles while it holds fewer than 4 per stored state, up to
  /// kMaxRecentRows (256 KiB).
  static constexpr std::size_t kMinRecentRows = 256;
  static constexpr std::size_t kMaxRecentRows = std::size_t{1} << 14;
  /// Fibonacci hashing: the key's multiple by 2^64 / phi, top bits. State keys are structured (base-5
  /// digits), and the multiply spreads neighbouring keys over the slots.
  std::size_t recent_slot(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> recent_shift_);
  }

  double* storage() { return dense_ ? dense_values_.data() : values_.data(); }
  const double* storage() const { return dense_ ? dense_values_.data() : values_.data(); }
  Row hashed_row(std::uint64_t key);  // the hash index's row of `key` (stored if new), then cached
  const double* hashed_find(std::uint64_t key) const;

  std::uint64_t state_count_;
  int width_;
  bool dense_;
  ZeroPages dense_values_;            // dense: the row of key k at k * width_
  std::vector<double> values_;        // hashed: the rows, back to back in the order stored
  std::unique_ptr<HashIndex> index_;  // hashed: key -> offset into values_
  std::vector<RecentRow> recent_;     // hashed: the cache in front of index_, a power of two of slots
  int recent_shift_ = 64;             // 64 - log2(recent_.size())
};

/// The row of the last key asked for, kept: a learner asks for the row of the state it is in when it
/// chooses and again when it learns, and the next state of a step is the state of the next decision.
class LastRow {
 public:
  /// The row of `key` in `table` (always the same table), looked up only when `key` is a new one.
  QTable::Row row(QTable& table, std::uint64_t key) {
    if (key != key_) {
      row_ = table.row(key);
      key_ = key;
    }
    return row_;
  }

 private:
  std::uint64_t key_ = ~std::uint64_t{0};  // the key whose row is row_ (none: no key is all ones)
  QTable::Row row_ = 0;
};

}  // namespace uavsim
