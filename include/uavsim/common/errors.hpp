#pragma once
// Errors that uavsim's libraries throw. The command line turns InputError into a one-line message and
// exit status 2; anything else is an internal failure (exit status 1).

#include <stdexcept>
#include <string>

namespace uavsim {

/// Bad input from the user: a scenario file, a command-line option, a platform file, a plugin.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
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
