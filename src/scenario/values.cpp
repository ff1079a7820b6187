#include "scenario/values.hpp"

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

Position parse_position(const std::string& key, const std::string& text) {
  const auto parts = split(text, ' ');
  if (parts.size() != 2) throw SettingError(key, text, "expected 'x y' in metres");
  return {parse_real(key, parts[0]), parse_real(key, parts[1])};
}

}  // namespace uavsim::reader
