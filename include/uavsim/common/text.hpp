#pragma once
// Text of outputs and messages. Every output file, message and generated scenario writes a double as the
// shortest decimal that reads back as the same double (std::to_chars), so that a value round-trips exactly;
// tables are formatted printf-style into strings as long as their values need.

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

namespace uavsim {

/// The shortest text that reads back as `value`: "0.1", "30000", "1e-07"; "nan", "inf", "-inf".
inline std::string shortest_text(double value) {
  if (std::isnan(value)) return "nan";  // to_chars would write "-nan" for a negative NaN
  char buffer[32];
  const auto written = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, written.ptr);
}

/// printf-style formatting into a string as long as the values need (no fixed buffer to truncate at).
template <class... Args>
std::string format_text(const char* format, Args... args) {
  const int size = std::snprintf(nullptr, 0, format, args...);
  if (size <= 0) return std::string();
  std::string text(static_cast<std::size_t>(size), '\0');
  std::snprintf(text.data(), text.size() + 1, format, args...);
  return text;
}

}  // namespace uavsim
