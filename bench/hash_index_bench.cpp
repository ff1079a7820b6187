// Which hash map indexes a hashed QTable: the key sequences of random training episodes (the states of n
// nodes with random priorities, in the order double-q looks them up), each look-up a find-or-insert into
// a table built from empty, as in a training run. Candidates: std::unordered_map, absl::flat_hash_map
// (what QTable uses) and a plain linear-probing table written here as a yardstick.

#include <absl/container/flat_hash_map.h>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <unordered_map>
#include <vector>

#include "uavsim/common/rng.hpp"

namespace {

// Keys (location * 5^n + sum_i Omega_i 5^i) of the states of `episodes` random tours of n nodes.
std::vector<std::uint64_t> episode_keys(int n, int episodes) {
  uavsim::Rng rng(1);
  std::vector<int> priority(n);
  for (int& p : priority) p = 1 + static_cast<int>(rng.below(4));
  std::vector<std::uint64_t> power(n + 1, 1);
  for (int i = 1; i <= n; ++i) power[i] = power[i - 1] * 5;
  std::vector<int> order(n);
  std::vector<std::uint64_t> keys;
  for (int e = 0; e < episodes; ++e) {
    std::iota(order.begin(), order.end(), 0);
    for (int i = n - 1; i > 0; --i) std::swap(order[i], order[rng.below(static_cast<std::uint32_t>(i + 1))]);
    std::uint64_t key = 0;
    for (int i = 0; i < n; ++i) key += priority[i] * power[i];
    int location = 0;
    for (int node : order) {
      keys.push_back(key);
      key += static_cast<std::uint64_t>(node + 1 - location) * power[n] - priority[node] * power[node];
      location = node + 1;
    }
  }
  return keys;
}

// Linear probing over a power-of-two array, Fibonacci hashing, grown at 3/4 load.
class LinearProbing {
 public:
  std::pair<std::uint32_t*, bool> try_emplace(std::uint64_t key, std::uint32_t value) {
    if ((size_ + 1) * 4 > keys_.size() * 3) grow();
    for (std::size_t i = slot(key);; i = (i + 1) & mask_) {
      if (keys_[i] == key) return {&values_[i], false};
      if (keys_[i] == kEmpty) {
        keys_[i] = key;
        values_[i] = value;
        ++size_;
        return {&values_[i], true};
      }
    }
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  std::size_t slot(std::uint64_t key) const { return (key * 0x9E3779B97F4A7C15ull) >> 32 & mask_; }
  void grow() {
    std::vector<std::uint64_t> keys(std::max<std::size_t>(16, keys_.size() * 2), kEmpty);
    std::vector<std::uint32_t> values(keys.size());
    keys.swap(keys_);
    values.swap(values_);
    mask_ = keys_.size() - 1;
    size_ = 0;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (keys[i] != kEmpty) try_emplace(keys[i], values[i]);
    }
  }
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> values_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

template <class Map>
void BM_HashIndex(benchmark::State& state) {
  const std::vector<std::uint64_t> keys = episode_keys(static_cast<int>(state.range(0)), 8000);
  for (auto _ : state) {
    Map map;
    std::uint32_t rows = 0;
    std::uint64_t sum = 0;
    for (std::uint64_t key : keys) {
      auto [slot, inserted] = map.try_emplace(key, rows);
      if (inserted) ++rows;
      if constexpr (std::is_same_v<Map, LinearProbing>) {
        sum += *slot;
      } else {
        sum += slot->second;
      }
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["time_per_lookup"] = benchmark::Counter(static_cast<double>(keys.size()),
                                                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK_TEMPLATE(BM_HashIndex, std::unordered_map<std::uint64_t, std::uint32_t>)->Arg(6)->Arg(9)->Arg(12);
BENCHMARK_TEMPLATE(BM_HashIndex, absl::flat_hash_map<std::uint64_t, std::uint32_t>)->Arg(6)->Arg(9)->Arg(12);
BENCHMARK_TEMPLATE(BM_HashIndex, LinearProbing)->Arg(6)->Arg(9)->Arg(12);

}  // namespace

BENCHMARK_MAIN();
