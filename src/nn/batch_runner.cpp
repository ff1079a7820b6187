// A network over whole batches, chunk by chunk on a worker pool. The gradient of the batch is
//   grad = (((grad_0 + grad_1) + grad_2) + ...) + grad_{K-1},
// each grad_k the gradient of chunk k's sets alone: the same sum, in the same order, with any thread count.

#include "uavsim/nn/batch_runner.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "uavsim/common/errors.hpp"

// Exported, as the header declares (the library is built with hidden visibility): GCC gives a function
// template's instantiations the visibility of its definition.
#pragma GCC visibility push(default)

namespace uavsim::nn {

template <typename Scalar>
SetQBatchRunner<Scalar>::SetQBatchRunner(WorkerPool& pool, int chunk_count) : pool_(pool), chunk_count_(chunk_count) {
  if (chunk_count < 1 || chunk_count > 1024) {
    throw InputError("set Q-network batches: chunk_count = " + std::to_string(chunk_count) + ", must be in [1, 1024]");
  }
  tapes_.resize(static_cast<std::size_t>(chunk_count));
  gradients_.resize(static_cast<std::size_t>(chunk_count));
}

template <typename Scalar>
void SetQBatchRunner<Scalar>::prepare(const SetBatch<Scalar>& batch) {
  chunk_bounds(batch.offsets(), {}, chunk_count_, bounds_);
}

template <typename Scalar>
void SetQBatchRunner<Scalar>::forward_all(const SetQNetwork<Scalar>& network, const SetBatch<Scalar>& batch,
                                          std::span<Scalar> q) {
  if (q.size() != static_cast<std::size_t>(batch.item_count())) {
    throw std::invalid_argument("forward_all: " + std::to_string(q.size()) + " outputs for " +
                                std::to_string(batch.item_count()) + " items");
  }
  prepare(batch);
  set_count_ = -1;  // this pass cannot be followed by a backward pass
  const auto offsets = batch.offsets();
  pool_.run(chunk_count_, [&](int k) {
    const int first = bounds_[static_cast<std::size_t>(k)], last = bounds_[static_cast<std::size_t>(k) + 1];
    const auto begin = static_cast<std::size_t>(offsets[first]), end = static_cast<std::size_t>(offsets[last]);
    network.forward_all(batch, first, last, tapes_[static_cast<std::size_t>(k)], q.subspan(begin, end - begin));
  });
}

template <typename Scalar>
void SetQBatchRunner<Scalar>::forward_chosen(const SetQNetwork<Scalar>& network, const SetBatch<Scalar>& batch,
                                             std::span<const int> chosen, std::span<Scalar> q) {
  const auto sets = static_cast<std::size_t>(batch.set_count());
  if (chosen.size() != sets || q.size() != sets) {
    throw std::invalid_argument("forward_chosen: " + std::to_string(chosen.size()) + " chosen items and " +
                                std::to_string(q.size()) + " outputs for " + std::to_string(sets) + " sets");
  }
  prepare(batch);
  pool_.run(chunk_count_, [&](int k) {
    const int first = bounds_[static_cast<std::size_t>(k)], last = bounds_[static_cast<std::size_t>(k) + 1];
    const auto begin = static_cast<std::size_t>(first), count = static_cast<std::size_t>(last - first);
    network.forward_chosen(batch, first, last, chosen.subspan(begin, count), tapes_[static_cast<std::size_t>(k)],
                           q.subspan(begin, count));
  });
  set_count_ = batch.set_count();
}

template <typename Scalar>
void SetQBatchRunner<Scalar>::backward_chosen(const SetQNetwork<Scalar>& network, std::span<const Scalar> dq,
                                              std::span<Scalar> gradient) {
  if (set_count_ < 0) throw std::invalid_argument("backward_chosen: no forward_chosen before");
  if (dq.size() != static_cast<std::size_t>(set_count_) || gradient.size() != network.parameter_count()) {
    throw std::invalid_argument("backward_chosen: " + std::to_string(dq.size()) + " dQ values for " +
                                std::to_string(set_count_) + " sets, a gradient of " + std::to_string(gradient.size()) +
                                " for " + std::to_string(network.parameter_count()) + " parameters");
  }
  pool_.run(chunk_count_, [&](int k) {
    const int first = bounds_[static_cast<std::size_t>(k)], last = bounds_[static_cast<std::size_t>(k) + 1];
    auto& part = gradients_[static_cast<std::size_t>(k)];
    part.assign(network.parameter_count(), Scalar(0));
    network.backward_chosen(tapes_[static_cast<std::size_t>(k)],
                            dq.subspan(static_cast<std::size_t>(first), static_cast<std::size_t>(last - first)), part);
  });
  add_in_order<Scalar>(pool_, gradients_, gradient);
}

template <typename Scalar>
void add_in_order(WorkerPool& pool, std::span<const std::vector<Scalar>> parts, std::span<Scalar> sum) {
  for (const auto& part : parts) {
    if (part.size() != sum.size()) throw std::invalid_argument("add_in_order: parts of different sizes");
  }
  // Slices of whole cache lines, so that two threads never write the same line.
  constexpr std::size_t kSlice = 4096;
  const auto slices = static_cast<int>((sum.size() + kSlice - 1) / kSlice);
  pool.run(slices, [&](int slice) {
    const std::size_t begin = static_cast<std::size_t>(slice) * kSlice;
    const std::size_t end = std::min(sum.size(), begin + kSlice);
    if (parts.empty()) {
      std::fill(sum.begin() + static_cast<std::ptrdiff_t>(begin), sum.begin() + static_cast<std::ptrdiff_t>(end), Scalar(0));
      return;
    }
    std::copy(parts[0].begin() + static_cast<std::ptrdiff_t>(begin), parts[0].begin() + static_cast<std::ptrdiff_t>(end),
              sum.begin() + static_cast<std::ptrdiff_t>(begin));
    for (std::size_t k = 1; k < parts.size(); ++k) {
      const Scalar* part = parts[k].data();
      for (std::size_t i = begin; i < end; ++i) sum[i] += part[i];
    }
  });
}

template class SetQBatchRunner<float>;
template class SetQBatchRunner<double>;
template void add_in_order<float>(WorkerPool&, std::span<const std::vector<float>>, std::span<float>);
template void add_in_order<double>(WorkerPool&, std::span<const std::vector<double>>, std::span<double>);

}  // namespace uavsim::nn

#pragma GCC visibility pop
