#pragma once
// A batch of sets of items in one block of memory: the items of all sets concatenated row-wise, the
// offsets of each set's first item (B + 1 of them, the last one the item count), and one row of global
// features per set. The set Q-network reads a batch as it is, with no copy: a set's items, row-major
// m x F, are also the column-major F x m matrix its first layer multiplies.
//
// Storage is std::vector, not Eigen::Matrix, so that code built with other SIMD flags than libuavsim_nn
// (see cmake/nn_simd.cmake) can own, fill and free a batch. The views are unaligned Eigen::Maps.

#include <Eigen/Core>

#include <cstddef>
#include <span>
#include <vector>

#pragma GCC visibility push(default)

namespace uavsim::nn {

/// A row-major dynamic matrix: one row per item, as a set's items are given.
template <typename Scalar>
using RowMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
/// A dynamic column vector.
template <typename Scalar>
using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
/// A read-only view of a row-major matrix (one row per item); its rows may be strided.
template <typename Scalar>
using ItemsRef = Eigen::Ref<const RowMatrix<Scalar>, 0, Eigen::OuterStride<>>;
/// A read-only view of a vector.
template <typename Scalar>
using VectorRef = Eigen::Ref<const Vector<Scalar>>;

/// B sets, each of m >= 0 items with F features, and G global features per set. Sets are appended; clear()
/// keeps the memory, so that refilling a batch of the same sizes allocates nothing.
template <typename Scalar>
class SetBatch {
 public:
  /// An empty batch of sets of items with `item_features` (F >= 1) features and `global_features`
  /// (G >= 0) per set; throws InputError otherwise.
  SetBatch(int item_features, int global_features);

  /// Appends a set: `items` has one row per item (any number of rows, 0 included, and F columns),
  /// `globals` has G values. Throws std::invalid_argument on other sizes.
  void add_set(ItemsRef<Scalar> items, VectorRef<Scalar> globals);
  /// Appends a set from raw memory: `items` holds m x F values row-major, `globals` G values.
  void add_set(std::span<const Scalar> items, std::span<const Scalar> globals);
  /// Removes every set; the memory is kept.
  void clear();
  /// Reserves room for `sets` sets and `items` items in all.
  void reserve(int sets, int items);

  int item_features() const { return item_features_; }       ///< F
  int global_features() const { return global_features_; }   ///< G
  int set_count() const { return static_cast<int>(offsets_.size()) - 1; }  ///< B
  int item_count() const { return offsets_.back(); }  ///< the number of items of all sets
  /// The number of items of set `set` (0 <= set < B).
  int item_count(int set) const { return offsets_[set + 1] - offsets_[set]; }
  /// B + 1 offsets: set b's items are rows offsets[b] .. offsets[b + 1] - 1 of items().
  std::span<const int> offsets() const { return offsets_; }
  /// All items, row-major, item_count() x F.
  const Scalar* items_data() const { return items_.data(); }
  /// All global features, row-major, B x G.
  const Scalar* globals_data() const { return globals_.data(); }
  /// All items, one row per item (item_count() x F).
  Eigen::Map<const RowMatrix<Scalar>> items() const {
    return {items_.data(), item_count(), item_features_};
  }
  /// The items of set `set` (item_count(set) x F).
  Eigen::Map<const RowMatrix<Scalar>> items(int set) const {
    return {items_.data() + static_cast<std::ptrdiff_t>(offsets_[set]) * item_features_, item_count(set),
            item_features_};
  }
  /// The global features of set `set` (G values).
  Eigen::Map<const Vector<Scalar>> globals(int set) const {
    return {globals_.data() + static_cast<std::ptrdiff_t>(set) * global_features_, global_features_};
  }

 private:
  int item_features_;
  int global_features_;
  std::vector<Scalar> items_;   // item_count() x F, row-major
  std::vector<int> offsets_{0};
  std::vector<Scalar> globals_;  // B x G, row-major
};

extern template class SetBatch<float>;
extern template class SetBatch<double>;

}  // namespace uavsim::nn

#pragma GCC visibility pop
