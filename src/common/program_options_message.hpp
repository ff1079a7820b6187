#pragma once
// Boost.Program_options' error messages, made safe to print.
//
// Boost fills a message such as "unrecognised option '%canonical_option%'" by replacing each %name%
// placeholder with the offending text until no placeholder is left
// (error_with_option_name::substitute_placeholders). Text that itself holds a placeholder, an option
// named "--%original_token%" say, is replaced forever: what() never returns (found by the fuzzer). So the
// offending text is given with each '%' written "\x25" (as one_line() writes control characters) before
// Boost formats the message.

#include <boost/program_options/errors.hpp>
#include <map>
#include <string>

namespace uavsim {

namespace detail {
/// Reaches the substitutions that Boost keeps protected in error_with_option_name (never constructed).
struct ProgramOptionsErrorAccess : boost::program_options::error_with_option_name {
  static std::map<std::string, std::string>& substitutions(boost::program_options::error_with_option_name& e) {
    return e.*(&ProgramOptionsErrorAccess::m_substitutions);
  }
};
}  // namespace detail

/// The message of `e`, its offending text with '%' escaped first. By non-const reference: it edits the
/// thrown object (which is not const) before asking it for its message.
inline std::string program_options_message(boost::program_options::error& e) {
  if (auto* named = dynamic_cast<boost::program_options::error_with_option_name*>(&e)) {
    for (auto& [name, text] : detail::ProgramOptionsErrorAccess::substitutions(*named)) {
      std::string safe;
      for (const char c : text) safe += c == '%' ? std::string("\\x25") : std::string(1, c);
      text = std::move(safe);
    }
  }
  return e.what();
}

}  // namespace uavsim
