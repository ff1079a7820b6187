#pragma once
// Text helpers of the study tools: numbers that read back exactly, CSV fields, shell words.

#include "uavsim/common/text.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace uavsim::study_text {

/// Numbers as everywhere else in uavsim: the shortest text that reads back as the same double.
using uavsim::shortest_text;

/// A CSV field (RFC 4180): quoted when it holds a comma, a quote or a line break.
inline std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

/// One word for a POSIX shell: single-quoted, a single quote written as '\''.
inline std::string shell_word(std::string_view text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

inline std::string shell_command(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) {
    if (!out.empty()) out += ' ';
    out += shell_word(w);
  }
  return out;
}

}  // namespace uavsim::study_text
