#include "uavsim/policy/q_table.hpp"

namespace uavsim {

QTable::QTable(std::uint64_t state_count, int action_count, std::size_t dense_limit_bytes)
    : action_count_(action_count) {
  const long double dense_bytes = static_cast<long double>(state_count) * action_count * sizeof(double);
  dense_ = dense_bytes <= static_cast<long double>(dense_limit_bytes);
  if (dense_) values_.assign(static_cast<std::size_t>(state_count) * action_count, 0.0);
}

std::size_t QTable::memory_bytes() const {
  std::size_t bytes = values_.capacity() * sizeof(double);
  if (!dense_) {
    // libstdc++ unordered_map: one node (next pointer, key, value, cached hash) per entry plus a bucket pointer.
    bytes += rows_.size() * (sizeof(void*) + sizeof(std::uint64_t) + sizeof(std::size_t) + sizeof(std::size_t));
    bytes += rows_.bucket_count() * sizeof(void*);
  }
  return bytes;
}

}  // namespace uavsim
