#pragma once
// A small persistent pool of threads for data-parallel passes over a batch, and the fixed chunking that
// makes them deterministic: a batch is split into a fixed number of chunks that depends on the batch
// alone, each chunk's results go to memory of its own, and they are reduced in chunk order, so the same
// inputs give bit-identical results with any number of threads.

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <span>
#include <thread>
#include <type_traits>
#include <vector>

#pragma GCC visibility push(default)

namespace uavsim::nn {

/// `threads` - 1 worker threads, plus the calling thread, which works too. run() is called from one thread
/// at a time.
class WorkerPool {
 public:
  /// A pool of `threads` threads in all (1 .. 256, else InputError); 1 runs everything on the caller.
  explicit WorkerPool(int threads = 2);
  /// Stops and joins the workers.
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;             ///< not copyable: owns threads
  WorkerPool& operator=(const WorkerPool&) = delete;  ///< not copyable

  int threads() const { return static_cast<int>(workers_.size()) + 1; }  ///< as constructed

  /// Calls task(i) once for every i in [0, count), spread over the threads in no set order, and returns
  /// when all are done. The first exception a task throws is rethrown here, after the others finished.
  template <typename Task>
  void run(int count, Task&& task) {
    run_erased(count, [](void* context, int i) { (*static_cast<std::remove_reference_t<Task>*>(context))(i); },
               &task);
  }

 private:
  using Erased = void (*)(void*, int);
  void run_erased(int count, Erased function, void* context);
  void work();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  std::uint64_t generation_ = 0;  // one per run(), under mutex_
  bool stopping_ = false;
  Erased function_ = nullptr;
  void* context_ = nullptr;
  int count_ = 0;
  int next_ = 0;       // the next task to claim, under mutex_
  int finished_ = 0;   // tasks done, under mutex_
  std::exception_ptr error_;
};

/// Splits sets [0, B) into `chunk_count` (>= 1) consecutive chunks of about equal cost, a set costing its
/// items plus one (plus its items in `other_offsets`, when not empty: the next states of transitions).
/// `bounds` gets chunk_count + 1 values: chunk k is sets bounds[k] .. bounds[k + 1] - 1 (possibly none).
/// A function of the offsets alone, never of the thread count.
void chunk_bounds(std::span<const int> offsets, std::span<const int> other_offsets, int chunk_count,
                  std::vector<int>& bounds);

}  // namespace uavsim::nn

#pragma GCC visibility pop
