#include "uavsim/policy/registry.hpp"

#include <stdexcept>

#include "uavsim/common/errors.hpp"

namespace uavsim {

PolicyOption PolicyOption::real(std::string key, std::string default_value, std::string help, Bounds bounds) {
  PolicyOption o{std::move(key), std::move(default_value), std::move(help)};
  o.kind = PolicyOptionKind::real;
  o.bounds = bounds;
  return o;
}

PolicyOption PolicyOption::integer(std::string key, std::string default_value, std::string help, long long min,
                                   long long max) {
  PolicyOption o{std::move(key), std::move(default_value), std::move(help)};
  o.kind = PolicyOptionKind::integer;
  o.min_integer = min;
  o.max_integer = max;
  return o;
}

PolicyOption PolicyOption::choice(std::string key, std::string default_value, std::string help,
                                  std::vector<std::string> choices) {
  PolicyOption o{std::move(key), std::move(default_value), std::move(help)};
  o.kind = PolicyOptionKind::choice;
  o.choices = std::move(choices);
  return o;
}

void PolicyOption::check(const std::string& section, const std::string& text) const {
  const std::string name = section + "." + key;
  switch (kind) {
    case PolicyOptionKind::text: return;
    case PolicyOptionKind::real: checked_real(name, text, bounds); return;
    case PolicyOptionKind::integer: checked_integer(name, text, min_integer, max_integer); return;
    case PolicyOptionKind::choice: checked_choice(name, text, choices); return;
  }
}

namespace {

/// The declarations of the registered policy whose section is `section`, in the registry, which never
/// removes a policy (null: none).
const std::vector<PolicyOption>* registered_options(const std::string& section) {
  for (const PolicyInfo* info : PolicyRegistry::global().all()) {
    if (PolicyRegistry::section_of(info->name) == section) return &info->options;
  }
  return nullptr;
}

}  // namespace

PolicyOptions::PolicyOptions(std::string section, const std::vector<PolicyOption>& keys,
                             std::map<std::string, std::string> values)
    : section_(std::move(section)), values_(std::move(values)),
      declared_(std::make_shared<const std::vector<PolicyOption>>(keys)) {
  for (const PolicyOption& option : keys) option.check(section_, text(option.key));
}

const PolicyOption& PolicyOptions::declared(const std::string& key, PolicyOptionKind kind) const {
  // Built from values alone (a program that builds a policy itself): the registered policy's declarations.
  const std::vector<PolicyOption>* declarations = declared_ != nullptr ? declared_.get() : registered_options(section_);
  if (declarations != nullptr) {
    for (const PolicyOption& option : *declarations) {
      if (option.key == key && option.kind == kind) return option;
    }
  }
  throw std::logic_error("policy section [" + section_ + "] declares no key '" + key + "' of that kind");
}

const std::string& PolicyOptions::text(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) throw InputError("policy section [" + section_ + "] has no key '" + key + "'");
  return it->second;
}

double PolicyOptions::real(const std::string& key) const {
  return checked_real(section_ + "." + key, text(key), declared(key, PolicyOptionKind::real).bounds);
}

long long PolicyOptions::integer(const std::string& key) const {
  const PolicyOption& o = declared(key, PolicyOptionKind::integer);
  return checked_integer(section_ + "." + key, text(key), o.min_integer, o.max_integer);
}

const std::string& PolicyOptions::choice(const std::string& key) const {
  const PolicyOption& o = declared(key, PolicyOptionKind::choice);
  checked_choice(section_ + "." + key, text(key), o.choices);
  return text(key);
}

double PolicyOptions::real(const std::string& key, double min, double max) const {
  return checked_real(section_ + "." + key, text(key), Bounds{min, max, false, false});
}

long PolicyOptions::integer(const std::string& key, long min, long max) const {
  return static_cast<long>(checked_integer(section_ + "." + key, text(key), min, max));
}

const std::string& PolicyOptions::choice(const std::string& key, const std::vector<std::string>& allowed) const {
  checked_choice(section_ + "." + key, text(key), allowed);
  return text(key);
}

PolicyRegistry& PolicyRegistry::global() {
  static PolicyRegistry registry;
  return registry;
}

void PolicyRegistry::add(PolicyInfo info) {
  const bool well_formed =
      !info.name.empty() && info.name != "help" &&
      info.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-") == std::string::npos;
  if (!well_formed) {
    throw InputError("policy name '" + info.name + "' is not valid: use lower-case letters, digits and '-'");
  }
  if (!info.make) throw InputError("policy '" + info.name + "' has no factory");
  if (policies_.count(info.name) != 0) {
    throw InputError("policy '" + info.name + "' is already registered");
  }
  std::string name = info.name;
  policies_.emplace(std::move(name), std::move(info));
}

const PolicyInfo* PolicyRegistry::find(std::string_view name) const {
  auto it = policies_.find(name);
  return it == policies_.end() ? nullptr : &it->second;
}

const PolicyInfo& PolicyRegistry::at(std::string_view name) const {
  if (const PolicyInfo* info = find(name)) return *info;
  throw InputError("unknown policy '" + std::string(name) + "': valid policies are " + names());
}

std::vector<const PolicyInfo*> PolicyRegistry::all() const {
  std::vector<const PolicyInfo*> out;
  for (const auto& [name, info] : policies_) out.push_back(&info);
  return out;
}

std::string PolicyRegistry::names() const {
  std::string out;
  for (const auto& [name, info] : policies_) out += (out.empty() ? "" : ", ") + name;
  return out;
}

std::string PolicyRegistry::section_of(std::string_view policy_name) {
  std::string section(policy_name);
  for (char& c : section) {
    if (c == '-') c = '_';
  }
  return section;
}

}  // namespace uavsim
