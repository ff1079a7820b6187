#include "uavsim/policy/q_table.hpp"

#include <sys/mman.h>

#include <new>
#include <utility>

namespace uavsim {

QTable::ZeroPages::ZeroPages(std::size_t count) : count_(count) {
  if (count == 0) return;
  void* p = ::mmap(nullptr, count * sizeof(double), PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE,
                   -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
  data_ = static_cast<double*>(p);
}

QTable::ZeroPages::ZeroPages(ZeroPages&& other) noexcept
    : data_(std::exchange(other.data_, nullptr)), count_(std::exchange(other.count_, 0)) {}

QTable::ZeroPages& QTable::ZeroPages::operator=(ZeroPages&& other) noexcept {
  std::swap(data_, other.data_);
  std::swap(count_, other.count_);
  return *this;
}

QTable::ZeroPages::~ZeroPages() {
  if (data_ != nullptr) ::munmap(data_, count_ * sizeof(double));
}

QTable::QTable(std::uint64_t state_count, int action_count, std::size_t dense_limit_bytes)
    : action_count_(action_count) {
  const long double dense_bytes = static_cast<long double>(state_count) * action_count * sizeof(double);
  dense_ = dense_bytes <= static_cast<long double>(dense_limit_bytes);
  if (dense_) dense_values_ = ZeroPages(static_cast<std::size_t>(state_count) * action_count);
}

std::size_t QTable::memory_bytes() const {
  if (dense_) return dense_values_.size() * sizeof(double);
  // libstdc++ unordered_map: one node (next pointer, key, value, cached hash) per entry plus a bucket pointer.
  std::size_t bytes = values_.capacity() * sizeof(double);
  bytes += rows_.size() * (sizeof(void*) + sizeof(std::uint64_t) + sizeof(std::size_t) + sizeof(std::size_t));
  bytes += rows_.bucket_count() * sizeof(void*);
  return bytes;
}

}  // namespace uavsim
