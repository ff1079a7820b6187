#include "scenario/values.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "uavsim/common/errors.hpp"

namespace uavsim::reader {

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  if (separator == ' ') {
    while (in >> part) parts.push_back(part);
  } else {
    while (std::getline(in, part, separator)) parts.push_back(trim(part));
  }
  return parts;
}

double parse_real(const std::string& key, const std::string& text) {
  double value = 0.0;
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (begin != end && *begin == '+') ++begin;
  auto [stop, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || stop != end || begin == end) throw SettingError(key, text, "not a number");
  if (!std::isfinite(value)) throw SettingError(key, text, "must be finite");
  return value;
}

long long parse_integer(const std::string& key, const std::string& text) {
  long long value = 0;
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (begin != end && *begin == '+') ++begin;
  auto [stop, ec] = std::from_chars(begin, end, value);
  if (ec == std::errc::result_out_of_range) throw SettingError(key, text, "out of range");
  if (ec != std::errc() || stop != end || begin == end) throw SettingError(key, text, "not an integer");
  return value;
}

Position parse_position(const std::string& key, const std::string& text) {
  const auto parts = split(text, ' ');
  if (parts.size() != 2) throw SettingError(key, text, "expected 'x y' in metres");
  return {parse_real(key, parts[0]), parse_real(key, parts[1])};
}

}  // namespace uavsim::reader
