#include "uavsim/policy/registry.hpp"

#include <cmath>

#include "uavsim/common/text.hpp"
#include "uavsim/common/errors.hpp"

namespace uavsim {

namespace {

std::string format_range(double min, double max) {
  return "[" + shortest_text(min) + ", " + shortest_text(max) + "]";
}

}  // namespace

const std::string& PolicyOptions::text(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) throw InputError("policy section [" + section_ + "] has no key '" + key + "'");
  return it->second;
}

double PolicyOptions::real(const std::string& key, double min, double max) const {
  const std::string& value = text(key);
  double parsed = 0.0;
  auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), parsed);
  if (ec != std::errc() || end != value.data() + value.size() || !std::isfinite(parsed)) {
    throw SettingError(section_ + "." + key, value, "not a finite number");
  }
  if (parsed < min || parsed > max) {
    throw SettingError(section_ + "." + key, value, "must be in " + format_range(min, max));
  }
  return parsed;
}

long PolicyOptions::integer(const std::string& key, long min, long max) const {
  const std::string& value = text(key);
  long parsed = 0;
  auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), parsed);
  if (ec != std::errc() || end != value.data() + value.size()) {
    throw SettingError(section_ + "." + key, value, "not an integer");
  }
  if (parsed < min || parsed > max) {
    throw SettingError(section_ + "." + key, value,
                       "must be in " + std::to_string(min) + ".." + std::to_string(max));
  }
  return parsed;
}

const std::string& PolicyOptions::choice(const std::string& key, const std::vector<std::string>& allowed) const {
  const std::string& value = text(key);
  std::string listed;
  for (const std::string& a : allowed) {
    if (a == value) return value;
    listed += (listed.empty() ? "" : ", ") + a;
  }
  throw SettingError(section_ + "." + key, value, "must be one of " + listed);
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
