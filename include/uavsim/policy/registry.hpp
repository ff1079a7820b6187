#pragma once
// Policies are chosen by name at run time. Each one registers a PolicyInfo: its name, a one-line summary
// (what --policy=help prints), the keys of its own settings section, and a factory. A new policy is one
// class and one registration:
//
//   const uavsim::PolicyRegistrar kMine{{"mine", "nearest node of the highest priority", {},
//       [](const uavsim::PolicyContext& c) { return std::make_unique<Mine>(c.problem); }}};

#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "uavsim/common/rng.hpp"
#include "uavsim/common/setting_checks.hpp"
#include "uavsim/policy/policy.hpp"

namespace uavsim {

/// The learning parameters shared by the learners ([training] alpha and gamma; defaults: Table I).
struct LearningParams {
  double alpha = 0.5;   ///< learning rate, in (0, 1]
  double gamma = 0.95;  ///< discount factor, in [0, 1]
};

/// What a policy key's value is. A key declared before kinds existed (a plugin's {key, default, help}) is
/// text: any value, for the policy to check when it is built.
enum class PolicyOptionKind { text, real, integer, choice };

/// A key of a policy's settings section: declared once, with its kind and bounds, checked by the reader
/// with the scenario schema's own checks (common/setting_checks.hpp).
struct PolicyOption {
  std::string key;            ///< "selector"
  std::string default_value;  ///< "random"
  std::string help;           ///< one line
  /// A file: a relative path given in a scenario file is taken from the file's folder (one given on the
  /// command line, from the working directory). The default value is never a path (a keyword: "shipped").
  bool path = false;
  PolicyOptionKind kind = PolicyOptionKind::text;  ///< what the reader checks the value as
  Bounds bounds{};                                              ///< real: the allowed values
  long long min_integer = std::numeric_limits<long long>::min();  ///< integer: the allowed values
  long long max_integer = std::numeric_limits<long long>::max();  ///< integer: the highest allowed
  std::vector<std::string> choices{};                           ///< choice: the allowed values

  /// A finite number within `bounds`.
  static PolicyOption real(std::string key, std::string default_value, std::string help, Bounds bounds);
  /// An integer in min..max.
  static PolicyOption integer(std::string key, std::string default_value, std::string help, long long min,
                              long long max);
  /// One of `choices`.
  static PolicyOption choice(std::string key, std::string default_value, std::string help,
                             std::vector<std::string> choices);
  /// Checks `text` as this key's value; throws SettingError naming "section.key".
  void check(const std::string& section, const std::string& text) const;
};

/// A policy's own settings: the keys of its section ([double_q] for double-q), each with its value as
/// text (its default when the scenario does not set it). Built from the policy's declarations, it checks
/// every value as declared (kind and bounds) when it is built: the reader builds one for every registered
/// policy, so that a bad value is refused whether or not the run uses that policy. The getters throw a
/// SettingError naming "section.key".
class PolicyOptions {
 public:
  PolicyOptions() = default;
  /// The keys of `section` with their values as text, unchecked (every key as if declared as text).
  PolicyOptions(std::string section, std::map<std::string, std::string> values)
      : section_(std::move(section)), values_(std::move(values)) {}
  /// The declared `keys` of `section` with their values; checks each value as its declaration says.
  PolicyOptions(std::string section, const std::vector<PolicyOption>& keys,
                std::map<std::string, std::string> values);

  const std::string& section() const { return section_; }  ///< "double_q"
  /// The value of `key` as text; throws InputError if the section has no such key.
  const std::string& text(const std::string& key) const;
  /// The value of a key declared real, within its declared bounds.
  double real(const std::string& key) const;
  /// The value of a key declared integer, within its declared min..max.
  long long integer(const std::string& key) const;
  /// The value of a key declared choice, one of its declared choices.
  const std::string& choice(const std::string& key) const;
  /// The value of `key` as a finite number in [min, max]; throws SettingError otherwise.
  double real(const std::string& key, double min, double max) const;
  /// The value of `key` as an integer in [min, max]; throws SettingError otherwise.
  long integer(const std::string& key, long min, long max) const;
  /// The value, which must be one of `allowed`.
  const std::string& choice(const std::string& key, const std::vector<std::string>& allowed) const;

 private:
  /// The declaration of `key`, which must be of `kind` (std::logic_error otherwise: a bug, not bad input).
  const PolicyOption& declared(const std::string& key, PolicyOptionKind kind) const;

  std::string section_;
  std::map<std::string, std::string> values_;
  std::shared_ptr<const std::vector<PolicyOption>> declared_;  ///< shared: scenarios are copied often (null: none)
};

/// Everything a factory may use to build a policy for one run.
struct PolicyContext {
  const DecisionProblem& problem;  ///< the problem the policy decides in
  const LearningParams& learning;  ///< [training] alpha and gamma
  const PolicyOptions& options;  ///< the policy's own section, defaults filled in
  Rng& rng;  ///< the run's one generator: all of the policy's randomness comes from it
};

/// A registered policy: what --policy=help says of it and how to build it.
struct PolicyInfo {
  std::string name;                   ///< what --policy names it by: lower case, digits and '-'
  std::string summary;                ///< one line for --policy=help
  std::vector<PolicyOption> options;  ///< keys of the section named section_of(name)
  std::function<std::unique_ptr<Policy>(const PolicyContext&)> make;  ///< builds one for a run
};

/// Policies by name. The global() one holds the built-in policies and those of loaded plugins.
class PolicyRegistry {
 public:
  /// The registry that the command line, the scenario reader and plugins use.
  static PolicyRegistry& global();

  /// Adds a policy. Throws InputError on an empty or malformed name, a name already taken, or no factory.
  void add(PolicyInfo info);
  /// The policy called `name`, or nullptr.
  const PolicyInfo* find(std::string_view name) const;
  /// The policy called `name`; throws InputError listing the valid names if there is none.
  const PolicyInfo& at(std::string_view name) const;
  /// Every policy, sorted by name.
  std::vector<const PolicyInfo*> all() const;
  /// The names, sorted, comma-separated.
  std::string names() const;

  /// The settings section of a policy: its name with '-' turned into '_' ("double-q" -> "double_q").
  static std::string section_of(std::string_view policy_name);

 private:
  std::map<std::string, PolicyInfo, std::less<>> policies_;
};

/// Registers a policy in the global registry when constructed (a static object per policy).
struct PolicyRegistrar {
  /// Adds `info` to the global registry.
  explicit PolicyRegistrar(PolicyInfo info) { PolicyRegistry::global().add(std::move(info)); }
};

}  // namespace uavsim
