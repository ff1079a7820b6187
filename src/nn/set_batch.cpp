#include "uavsim/nn/set_batch.hpp"

#include <stdexcept>
#include <string>

#include "uavsim/common/errors.hpp"

namespace uavsim::nn {

template <typename Scalar>
SetBatch<Scalar>::SetBatch(int item_features, int global_features)
    : item_features_(item_features), global_features_(global_features) {
  if (item_features < 1) throw InputError("SetBatch: item_features = " + std::to_string(item_features) + ", must be >= 1");
  if (global_features < 0) {
    throw InputError("SetBatch: global_features = " + std::to_string(global_features) + ", must be >= 0");
  }
}

template <typename Scalar>
void SetBatch<Scalar>::add_set(ItemsRef<Scalar> items, VectorRef<Scalar> globals) {
  if (items.rows() > 0 && items.cols() != item_features_) {
    throw std::invalid_argument("SetBatch::add_set: items have " + std::to_string(items.cols()) +
                                " columns, the batch " + std::to_string(item_features_) + " item features");
  }
  if (globals.size() != global_features_) {
    throw std::invalid_argument("SetBatch::add_set: " + std::to_string(globals.size()) +
                                " global features, the batch has " + std::to_string(global_features_));
  }
  for (Eigen::Index i = 0; i < items.rows(); ++i) {
    const Scalar* row = items.data() + i * items.outerStride();
    items_.insert(items_.end(), row, row + item_features_);
  }
  globals_.insert(globals_.end(), globals.data(), globals.data() + global_features_);
  offsets_.push_back(offsets_.back() + static_cast<int>(items.rows()));
}

template <typename Scalar>
void SetBatch<Scalar>::add_set(std::span<const Scalar> items, std::span<const Scalar> globals) {
  if (items.size() % static_cast<std::size_t>(item_features_) != 0) {
    throw std::invalid_argument("SetBatch::add_set: " + std::to_string(items.size()) +
                                " item values, not a multiple of " + std::to_string(item_features_) + " features");
  }
  if (globals.size() != static_cast<std::size_t>(global_features_)) {
    throw std::invalid_argument("SetBatch::add_set: " + std::to_string(globals.size()) +
                                " global features, the batch has " + std::to_string(global_features_));
  }
  items_.insert(items_.end(), items.begin(), items.end());
  globals_.insert(globals_.end(), globals.begin(), globals.end());
  offsets_.push_back(offsets_.back() + static_cast<int>(items.size() / static_cast<std::size_t>(item_features_)));
}

template <typename Scalar>
void SetBatch<Scalar>::clear() {
  items_.clear();
  globals_.clear();
  offsets_.resize(1);
}

template <typename Scalar>
void SetBatch<Scalar>::reserve(int sets, int items) {
  items_.reserve(static_cast<std::size_t>(items) * static_cast<std::size_t>(item_features_));
  globals_.reserve(static_cast<std::size_t>(sets) * static_cast<std::size_t>(global_features_));
  offsets_.reserve(static_cast<std::size_t>(sets) + 1);
}

template class SetBatch<float>;
template class SetBatch<double>;

}  // namespace uavsim::nn
