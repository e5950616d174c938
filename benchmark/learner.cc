// SPDX-License-Identifier: MIT
#include "benchmark/learner.h"

#include <algorithm>
#include <cmath>

#include "suites/core/error.h"

namespace osil {

json Budget::to_json() const {
  return {{"name", name}, {"dataset_scale", dataset_scale}, {"min_episodes_per_split", min_episodes_per_split}};
}

std::vector<std::string> budget_names() { return {"smoke", "quick", "standard", "paper"}; }

Budget parse_budget(const std::string& name) {
  Budget b;
  b.name = name;
  if (name == "smoke") {
    b.dataset_scale = "smoke";
    b.min_episodes_per_split = 20;
  } else if (name == "quick" || name == "standard" || name == "paper") {
    b.dataset_scale = "full";
    b.min_episodes_per_split = 300;
  } else {
    throw InputError("unknown budget '" + name + "'; expected one of: " + join(budget_names()));
  }
  return b;
}

void Learner::set_options(const std::vector<std::pair<std::string, std::string>>& options) {
  if (!options.empty()) throw InputError("this learner takes no --learner-option (got '" + options[0].first + "')");
}

LearnerRegistry& LearnerRegistry::instance() {
  static LearnerRegistry registry;
  return registry;
}

int LearnerRegistry::add(const std::string& name, const std::string& description, LearnerFactory factory) {
  for (const Entry& e : entries_)
    if (e.name == name) throw InputError("learner '" + name + "' is registered twice");
  if (name.empty() || name.find_first_of("/ :\\") != std::string::npos)
    throw InputError("learner name '" + name + "' must be non-empty without '/', ':', '\\' or spaces");
  entries_.push_back({name, description, std::move(factory)});
  return static_cast<int>(entries_.size());
}

std::unique_ptr<Learner> LearnerRegistry::create(const std::string& name) const {
  for (const Entry& e : entries_)
    if (e.name == name) return e.factory();
  std::vector<std::string> names;
  for (const Entry& e : entries()) names.push_back(e.name);
  throw InputError("unknown learner '" + name + "'; expected one of: " + join(names) +
                   " (or load one with --plugin lib.so)");
}

std::vector<LearnerRegistry::Entry> LearnerRegistry::entries() const {
  std::vector<Entry> out = entries_;
  std::sort(out.begin(), out.end(), [](const Entry& a, const Entry& b) { return a.name < b.name; });
  return out;
}

}  // namespace osil
