// The worker pool and the chunking of a batch.
//
// Chunk boundaries: with cost(b) = items(b) + 1 (+ other_items(b)) and K(b) = sum_{b' < b} cost(b'), chunk k
// starts at the first set b with K(b) * chunks >= k * K(B): chunks of about K(B) / chunks each.

#include "uavsim/nn/worker_pool.hpp"

#include <stdexcept>
#include <string>

#include "uavsim/common/errors.hpp"

namespace uavsim::nn {

WorkerPool::WorkerPool(int threads) {
  if (threads < 1 || threads > 256) {
    throw InputError("worker pool: threads = " + std::to_string(threads) + ", must be in [1, 256]");
  }
  workers_.reserve(static_cast<std::size_t>(threads - 1));
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this] { work(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& worker : workers_) worker.join();
}

void WorkerPool::work() {
  std::uint64_t seen = 0;
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
    if (stopping_) return;
    seen = generation_;
    while (next_ < count_) {
      const int task = next_++;
      const Erased function = function_;
      void* const context = context_;
      lock.unlock();
      std::exception_ptr error;
      try {
        function(context, task);
      } catch (...) {
        error = std::current_exception();
      }
      lock.lock();
      if (error && !error_) error_ = error;
      if (++finished_ == count_) done_.notify_one();
    }
  }
}

void WorkerPool::run_erased(int count, Erased function, void* context) {
  if (count <= 0) return;
  if (workers_.empty() || count == 1) {  // nothing to share: no wake-up to pay for
    for (int task = 0; task < count; ++task) function(context, task);
    return;
  }
  std::unique_lock lock(mutex_);
  function_ = function;
  context_ = context;
  count_ = count;
  next_ = 0;
  finished_ = 0;
  error_ = nullptr;
  ++generation_;
  lock.unlock();
  wake_.notify_all();
  lock.lock();
  while (next_ < count_) {  // the caller works too
    const int task = next_++;
    lock.unlock();
    std::exception_ptr error;
    try {
      function(context, task);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    if (error && !error_) error_ = error;
    ++finished_;
  }
  done_.wait(lock, [&] { return finished_ == count_; });
  const std::exception_ptr error = error_;
  error_ = nullptr;
  count_ = 0;  // a worker waking late finds nothing to claim
  lock.unlock();
  if (error) std::rethrow_exception(error);
}

void chunk_bounds(std::span<const int> offsets, std::span<const int> other_offsets, int chunk_count,
                  std::vector<int>& bounds) {
  if (chunk_count < 1) throw InputError("chunk count " + std::to_string(chunk_count) + ", must be >= 1");
  const int sets = offsets.empty() ? 0 : static_cast<int>(offsets.size()) - 1;
  if (sets == 0) {
    bounds.assign(static_cast<std::size_t>(chunk_count) + 1, 0);
    return;
  }
  const bool other = !other_offsets.empty();
  if (other && other_offsets.size() != offsets.size()) {
    throw std::invalid_argument("chunk_bounds: " + std::to_string(offsets.size()) + " offsets and " +
                                std::to_string(other_offsets.size()) + " other offsets");
  }
  auto cumulative = [&](int b) {  // the cost of sets [0, b)
    std::int64_t cost = static_cast<std::int64_t>(offsets[b] - offsets[0]) + b;
    if (other) cost += other_offsets[b] - other_offsets[0];
    return cost;
  };
  const std::int64_t total = cumulative(sets);
  bounds.resize(static_cast<std::size_t>(chunk_count) + 1);
  int b = 0;
  for (int k = 0; k <= chunk_count; ++k) {
    while (b < sets && cumulative(b) * chunk_count < static_cast<std::int64_t>(k) * total) ++b;
    bounds[static_cast<std::size_t>(k)] = b;
  }
  bounds[static_cast<std::size_t>(chunk_count)] = sets;
}

}  // namespace uavsim::nn
