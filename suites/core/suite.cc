// SPDX-License-Identifier: MIT
#include "suites/core/suite.h"

#include <algorithm>

#include "suites/core/error.h"

namespace osil {

void Suite::require_setting(const std::string& setting) const {
  std::vector<std::string> known;
  for (const SettingInfo& s : settings()) {
    if (s.name == setting) return;
    known.push_back(s.name);
  }
  throw InputError("unknown setting '" + setting + "' for suite '" + name() + "'; expected one of: " + join(known));
}

json Suite::expert_report(const std::string&, int, uint64_t) const {
  throw InputError("suite '" + name() + "' has no expert report (the MuJoCo suites have one)");
}

SuiteRegistry& SuiteRegistry::instance() {
  static SuiteRegistry registry;
  return registry;
}

int SuiteRegistry::add(const std::string& name, SuiteFactory factory) {
  entries_.emplace_back(name, std::move(factory));
  return static_cast<int>(entries_.size());
}

std::unique_ptr<Suite> SuiteRegistry::create(const std::string& name) const {
  for (const auto& [n, f] : entries_)
    if (n == name) return f();
  throw InputError("unknown suite '" + name + "'; expected one of: " + join(names()));
}

std::vector<std::string> SuiteRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& e : entries_) out.push_back(e.first);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace osil
