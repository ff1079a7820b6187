#pragma once
// Errors that uavsim's libraries throw. The command line turns InputError into a one-line message and
// exit status 2; anything else is an internal failure (exit status 1).

#include <stdexcept>
#include <string>

namespace uavsim {

/// `text` with its control characters escaped ("\n", "\x01"): what quotes user input in a one-line message.
inline std::string one_line(const std::string& text) {
  static const char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u != 0x7f) {
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else {
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 0xf];
    }
  }
  return out;
}

/// Bad input from the user: a scenario file, a command-line option, a platform file, a plugin. The message
/// is one line: control characters from the input are escaped.
class InputError : public std::runtime_error {
 public:
  /// The error `what`, its control characters escaped.
  explicit InputError(const std::string& what) : std::runtime_error(one_line(what)) {}
  /// The error `what`, its control characters escaped.
  explicit InputError(const char* what) : InputError(std::string(what)) {}
};

/// A setting with a bad value. `key` is the dotted name ("uav.speed_mps"), so that the scenario reader can
/// add where the value came from (file and line, or the command line).
class SettingError : public InputError {
 public:
  /// `key` = 'value': problem, as the message.
  SettingError(std::string key, std::string value, const std::string& problem)
      : InputError(key + " = '" + value + "': " + problem), key_(std::move(key)), value_(std::move(value)),
        problem_(problem) {}
  const std::string& key() const { return key_; }  ///< the dotted key
  const std::string& value() const { return value_; }  ///< the value as given
  const std::string& problem() const { return problem_; }  ///< what is wrong with it

 private:
  std::string key_;
  std::string value_;
  std::string problem_;
};

}  // namespace uavsim
