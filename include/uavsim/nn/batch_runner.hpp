#pragma once
// A SetQNetwork over whole batches: the batch is split into a fixed number of chunks (chunk_bounds()), each
// chunk runs on a worker of the pool with a tape and a gradient of its own, and the chunks' gradients are
// added in chunk order. The same batch gives bit-identical results whatever the pool's thread count.

#include <span>
#include <vector>

#include "uavsim/nn/set_q_network.hpp"
#include "uavsim/nn/worker_pool.hpp"

#pragma GCC visibility push(default)

namespace uavsim::nn {

/// Runs one network's batched forward and backward passes on a WorkerPool, with memory kept from call to
/// call (nothing allocated once the largest batch has been seen).
template <typename Scalar>
class SetQBatchRunner {
 public:
  /// A runner on `pool` (which must outlive it) splitting every batch into `chunk_count` chunks (1 .. 1024,
  /// else InputError). The chunk count, not the thread count, fixes the order of every sum.
  explicit SetQBatchRunner(WorkerPool& pool, int chunk_count = 8);

  int chunk_count() const { return chunk_count_; }  ///< as constructed

  /// Q-values of every item of every set of `batch`: `q` gets batch.item_count() values, in batch order.
  void forward_all(const SetQNetwork<Scalar>& network, const SetBatch<Scalar>& batch, std::span<Scalar> q);
  /// Q-values of one item per set: set b's item chosen[b]; `q` gets batch.set_count() values (0 for an
  /// empty set). Keeps what backward_chosen() needs.
  void forward_chosen(const SetQNetwork<Scalar>& network, const SetBatch<Scalar>& batch,
                      std::span<const int> chosen, std::span<Scalar> q);
  /// Gradient of sum_b dq[b] Q_b (the Q-values of the last forward_chosen(), on the same network and the
  /// same, unchanged, batch) with respect to every parameter: written to `gradient` (parameter_count()
  /// values).
  void backward_chosen(const SetQNetwork<Scalar>& network, std::span<const Scalar> dq, std::span<Scalar> gradient);

 private:
  void prepare(const SetBatch<Scalar>& batch);

  WorkerPool& pool_;
  int chunk_count_;
  std::vector<int> bounds_;
  std::vector<SetQTape<Scalar>> tapes_;
  std::vector<std::vector<Scalar>> gradients_;  // one per chunk
  int set_count_ = -1;                          // of the last forward_chosen, -1 before any
};

extern template class SetQBatchRunner<float>;
extern template class SetQBatchRunner<double>;

/// Adds `parts` into `sum` (all of one size) in the order of `parts`, element by element, on the pool:
/// sum[i] = ((parts[0][i] + parts[1][i]) + ...), the same with any thread count.
template <typename Scalar>
void add_in_order(WorkerPool& pool, std::span<const std::vector<Scalar>> parts, std::span<Scalar> sum);

extern template void add_in_order<float>(WorkerPool&, std::span<const std::vector<float>>, std::span<float>);
extern template void add_in_order<double>(WorkerPool&, std::span<const std::vector<double>>, std::span<double>);

}  // namespace uavsim::nn

#pragma GCC visibility pop
