#pragma once
// A content hash for recognising a file again: the sweep's record of a scenario file (command.txt) and the
// policy file's record of a platform file. Not cryptographic: it notices edits, not forgeries.

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace uavsim {

/// FNV-1a (64 bit) of `text`, as 16 lower-case hex digits.
inline std::string fnv1a64_hex(std::string_view text) {
  std::uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : text) hash = (hash ^ c) * 1099511628211ull;
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(hash));
  return buffer;
}

}  // namespace uavsim
