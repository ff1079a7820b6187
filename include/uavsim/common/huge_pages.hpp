#pragma once
// Large records backed by transparent huge pages. Memory a process touches for the first time costs a page
// fault per 4 KiB page, and under a hypervisor a fault is dear: the offline trainer's per-episode records
// (80 bytes and an order a training episode) faulted page by page (docs/performance.md, "The offline
// trainer's per-decision path"). Linux's default
// THP mode ("madvise") gives 2 MiB pages only to memory that asks for them, so a large buffer asks here,
// once its storage is allocated and before it is written. Only a hint: where the kernel has no huge page,
// or on a kernel without THP, the memory behaves as before (and the results never depend on it).

#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace uavsim {

/// Asks the kernel to back the whole 2 MiB pages inside [data, data + bytes) with huge pages. A no-op for
/// buffers under 2 MiB and off Linux.
inline void advise_huge_pages(const void* data, std::size_t bytes) noexcept {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHugePageBytes = std::uintptr_t{2} << 20;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kHugePageBytes - 1) & ~(kHugePageBytes - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHugePageBytes - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

/// Reserves room for `count` elements in `v`, its storage asking for huge pages (advise_huge_pages).
template <class T>
void reserve_on_huge_pages(std::vector<T>& v, std::size_t count) {
  v.reserve(count);
  advise_huge_pages(v.data(), v.capacity() * sizeof(T));
}

}  // namespace uavsim
