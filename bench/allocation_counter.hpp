#pragma once
// Counts the C++ heap allocations (operator new) of the benchmark process, to show which loops allocate
// per step. Include it in exactly one translation unit of a benchmark binary: it replaces the global
// operator new and delete there.

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <new>

namespace uavsim::bench {

struct AllocationCount {
  std::uint64_t count = 0;
};

inline std::atomic<std::uint64_t> g_allocations{0};

inline AllocationCount allocations() { return {g_allocations.load(std::memory_order_relaxed)}; }

}  // namespace uavsim::bench

// The replacements below pair malloc with free on purpose; GCC cannot see that through operator new.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t bytes) {
  uavsim::bench::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(bytes == 0 ? 1 : bytes)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t bytes) { return operator new(bytes); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
