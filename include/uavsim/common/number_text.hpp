#pragma once
// Numbers as text. Every output file, message and generated scenario writes a double as the shortest
// decimal that reads back as the same double (std::to_chars), so that a value round-trips exactly.

#include <charconv>
#include <cmath>
#include <string>

namespace uavsim {

/// The shortest text that reads back as `value`: "0.1", "30000", "1e-07"; "nan", "inf", "-inf".
inline std::string shortest_text(double value) {
  if (std::isnan(value)) return "nan";  // to_chars would write "-nan" for a negative NaN
  char buffer[32];
  const auto written = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, written.ptr);
}

}  // namespace uavsim
