#pragma once
// The scenario reader's value parsers: what a key's text means as a number, a list or a position. Each
// throws a SettingError naming the key and the text, so that the reader can add the file and line.
// Private to libuavsim_scenario (not installed).

#include <string>
#include <vector>

#include "uavsim/common/setting_checks.hpp"  // parse_real, parse_integer
#include "uavsim/model/geometry.hpp"

namespace uavsim::reader {

/// `s` without leading and trailing blanks.
std::string trim(const std::string& s);

/// The parts of `text` between `separator`s, each trimmed; for ' ', the words (runs of blanks separate).
std::vector<std::string> split(const std::string& text, char separator);

/// 'x y' in metres.
Position parse_position(const std::string& key, const std::string& text);

}  // namespace uavsim::reader
