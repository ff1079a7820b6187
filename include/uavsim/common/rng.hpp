#pragma once
// The one random generator of a run. std:: distributions are implementation-defined, so uavsim draws
// from std::mt19937_64 (fully specified by the standard) with its own transforms: the same seed gives
// the same numbers with any standard library.

#include <cstdint>
#include <random>
#include <string_view>

namespace uavsim {

/// A seeded random generator (std::mt19937_64) with transforms of its own, reproducible everywhere.
class Rng {
 public:
  /// A generator seeded with `seed`.
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  /// A generator for one part of a run (one policy's run, say), independent of the other parts and of
  /// the order in which they run: seeded from the run's seed and a stable hash of `stream`.
  static Rng for_stream(std::uint64_t seed, std::string_view stream) {
    std::uint64_t hash = 14695981039346656037ull;  // FNV-1a, 64 bit
    for (unsigned char c : stream) hash = (hash ^ c) * 1099511628211ull;
    std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                           static_cast<std::uint32_t>(hash), static_cast<std::uint32_t>(hash >> 32)};
    Rng rng(0);
    rng.engine_.seed(sequence);
    return rng;
  }

  /// Uniform in [0, 1), 53 random bits.
  double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  /// Uniform integer in [0, n), n >= 1 (Lemire's multiply-shift with rejection: no modulo bias).
  std::uint32_t below(std::uint32_t n) {
    std::uint64_t product = static_cast<std::uint64_t>(static_cast<std::uint32_t>(engine_() >> 32)) * n;
    auto low = static_cast<std::uint32_t>(product);
    if (low < n) {
      const std::uint32_t threshold = static_cast<std::uint32_t>(-n) % n;
      while (low < threshold) {
        product = static_cast<std::uint64_t>(static_cast<std::uint32_t>(engine_() >> 32)) * n;
        low = static_cast<std::uint32_t>(product);
      }
    }
    return static_cast<std::uint32_t>(product >> 32);
  }

  /// A fair coin.
  bool coin() { return (engine_() >> 63) != 0; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace uavsim
