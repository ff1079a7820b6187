#pragma once
/// @file
/// The checks of a setting's text, one home for all of them: the scenario's keys (the settings schema) and
/// every policy's own keys (PolicyOption) read their values through these. Each throws a SettingError
/// naming the key and the text, so that the reader can add the file and line.

#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include "uavsim/common/errors.hpp"
#include "uavsim/common/text.hpp"

namespace uavsim {

/// An interval of allowed values; open ends exclude the bound.
struct Bounds {
  double min = -INFINITY;  ///< the lowest allowed value
  double max = INFINITY;   ///< the highest allowed value
  bool min_open = false;   ///< min itself excluded
  bool max_open = false;   ///< max itself excluded

  /// Whether `v` is allowed.
  bool contains(double v) const { return (min_open ? v > min : v >= min) && (max_open ? v < max : v <= max); }
  /// The interval as an error says it: "> 0", "in [0, 1]".
  std::string describe() const {
    if (std::isinf(max)) return std::string(min_open ? "> " : ">= ") + shortest_text(min);
    if (std::isinf(min)) return std::string(max_open ? "< " : "<= ") + shortest_text(max);
    return std::string("in ") + (min_open ? "(" : "[") + shortest_text(min) + ", " + shortest_text(max) +
           (max_open ? ")" : "]");
  }
};

/// A finite number (a leading '+' allowed, nothing after it).
inline double parse_real(const std::string& key, const std::string& text) {
  double value = 0.0;
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (begin != end && *begin == '+') ++begin;
  auto [stop, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || stop != end || begin == end) throw SettingError(key, text, "not a number");
  if (!std::isfinite(value)) throw SettingError(key, text, "must be finite");
  return value;
}

/// An integer that fits a long long (a leading '+' allowed, nothing after it).
inline long long parse_integer(const std::string& key, const std::string& text) {
  long long value = 0;
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (begin != end && *begin == '+') ++begin;
  auto [stop, ec] = std::from_chars(begin, end, value);
  if (ec == std::errc::result_out_of_range) throw SettingError(key, text, "out of range");
  if (ec != std::errc() || stop != end || begin == end) throw SettingError(key, text, "not an integer");
  return value;
}

/// A finite number within `bounds`.
inline double checked_real(const std::string& key, const std::string& text, const Bounds& bounds) {
  const double v = parse_real(key, text);
  if (!bounds.contains(v)) throw SettingError(key, text, "must be " + bounds.describe());
  return v;
}

/// An integer in min..max.
inline long long checked_integer(const std::string& key, const std::string& text, long long min, long long max) {
  const long long v = parse_integer(key, text);
  if (v < min || v > max) {
    throw SettingError(key, text, "must be in " + std::to_string(min) + ".." + std::to_string(max));
  }
  return v;
}

/// The index of `text` among `names`.
inline std::size_t checked_choice(const std::string& key, const std::string& text,
                                  const std::vector<std::string>& names) {
  std::string listed;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == text) return i;
    listed += (listed.empty() ? "" : ", ") + names[i];
  }
  throw SettingError(key, text, "must be one of " + listed);
}

}  // namespace uavsim
