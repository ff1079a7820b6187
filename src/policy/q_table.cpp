#include "uavsim/policy/q_table.hpp"

#include <sys/mman.h>

#include <absl/container/flat_hash_map.h>
#include <algorithm>
#include <bit>
#include <new>
#include <utility>

namespace uavsim {

struct QTable::HashIndex {
  absl::flat_hash_map<std::uint64_t, Row> rows;
};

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

QTable::QTable(std::uint64_t state_count, int width, std::size_t dense_limit_bytes)
    : state_count_(state_count), width_(width) {
  const long double dense_bytes = static_cast<long double>(state_count) * width * sizeof(double);
  dense_ = dense_bytes <= static_cast<long double>(dense_limit_bytes);
  if (dense_) {
    dense_values_ = ZeroPages(static_cast<std::size_t>(state_count) * width);
  } else {
    index_ = std::make_unique<HashIndex>();
    recent_.assign(kMinRecentRows, RecentRow{kNoKey, 0});
    recent_shift_ = 64 - std::countr_zero(kMinRecentRows);
  }
}

QTable::~QTable() = default;
QTable::QTable(QTable&&) noexcept = default;
QTable& QTable::operator=(QTable&&) noexcept = default;

QTable::Row QTable::hashed_row(std::uint64_t key) {
  auto [slot, inserted] = index_->rows.try_emplace(key, values_.size());
  const Row row = slot->second;
  if (inserted) {
    values_.resize(values_.size() + width_, 0.0);
    // Fewer than 4 slots per stored state: twice the slots, refilled as keys are asked for again.
    if (recent_.size() < kMaxRecentRows && index_->rows.size() * 4 > recent_.size()) {
      recent_.assign(recent_.size() * 2, RecentRow{kNoKey, 0});
      --recent_shift_;
    }
  }
  recent_[recent_slot(key)] = RecentRow{key, row};
  return row;
}

const double* QTable::hashed_find(std::uint64_t key) const {
  auto slot = index_->rows.find(key);
  return slot == index_->rows.end() ? nullptr : values_.data() + slot->second;
}

void QTable::for_each_row(const std::function<void(std::uint64_t, const double*)>& f) const {
  if (dense_) {
    for (std::uint64_t key = 0; key < state_count_; ++key) f(key, dense_values_.data() + key * width_);
  } else {
    for (const auto& [key, row] : index_->rows) f(key, values_.data() + row);
  }
}

LearnedTable QTable::learned(std::string name) const {
  LearnedTable out{std::move(name), width_, state_count_, {}};
  for_each_row([&](std::uint64_t key, const double* values) {
    if (std::all_of(values, values + width_, [](double v) { return v == 0.0; })) return;
    out.rows.emplace_back(key, std::vector<double>(values, values + width_));
  });
  // In key order, so that the same table always gives the same rows (a hashed table's order is its own).
  std::sort(out.rows.begin(), out.rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return out;
}

void QTable::load(const LearnedTable& table) {
  for (const auto& [key, row] : table.rows) std::copy(row.begin(), row.end(), values(key));
}

std::size_t QTable::stored_states() const {
  return dense_ ? dense_values_.size() / width_ : index_->rows.size();
}

std::size_t QTable::memory_bytes() const {
  if (dense_) return dense_values_.size() * sizeof(double);
  // absl::flat_hash_map: one slot (key and row) and one control byte per bucket, plus a group of control
  // bytes for the probe's wrap-around.
  const std::size_t buckets = index_->rows.bucket_count();
  return values_.capacity() * sizeof(double) + buckets * (sizeof(std::uint64_t) + sizeof(Row) + 1) + 16 +
         recent_.capacity() * sizeof(RecentRow);
}

}  // namespace uavsim
