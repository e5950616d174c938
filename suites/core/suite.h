// SPDX-License-Identifier: MIT
// A suite: its settings, a dataset generator (the suite's own expert), and an env factory.
// Suites register themselves with one line: OSIL_REGISTER_SUITE(MySuite).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "suites/core/demo.h"
#include "suites/core/env.h"

namespace osil {

struct SettingInfo {
  std::string name;  ///< Typed by users, e.g. "single-map/obstacles/coords".
  std::string description;
};

class Suite {
 public:
  virtual ~Suite() = default;
  virtual std::string name() const = 0;
  virtual std::string description() const = 0;
  virtual std::vector<SettingInfo> settings() const = 0;
  /// Success definition, recorded in run files (name, threshold, when).
  virtual json success_definition() const = 0;
  /// The full configuration a setting resolves to (recorded in run files; hashed into the cell id).
  virtual json setting_config(const std::string& setting) const = 0;
  /// Deterministic: the same (setting, seed, scale) gives the same dataset, byte for byte.
  /// scale: "full" (the paper's sizes) or "smoke" (a few demos, for tests).
  virtual Dataset generate_dataset(const std::string& setting, uint64_t seed, const std::string& scale) const = 0;
  /// Checks a dataset belongs to this suite and setting (dimensions, worlds); throws InputError.
  virtual void validate_dataset(const Dataset& d, const std::string& setting) const = 0;
  virtual std::unique_ptr<Env> make_env(const std::string& setting, const Dataset& d) const = 0;
  /// How often the suite's expert succeeds on `variants` fresh task variants of a setting (the start distribution
  /// the dataset generator draws from, before it drops failures), with and without the disturbance, per region of
  /// the variant space. Throws InputError for a suite without one.
  virtual json expert_report(const std::string& setting, int variants, uint64_t dataset_seed) const;
  /// What kind of task this is, for learners' presets (Learner::set_domain): "maze", "robotics" or "manipulation" (robotics whose episodes can fail).
  virtual std::string domain() const { return "maze"; }
  /// Throws InputError listing the known settings when `setting` is not one of them.
  void require_setting(const std::string& setting) const;
};

using SuiteFactory = std::function<std::unique_ptr<Suite>()>;

/// Global suite registry (static registration; see OSIL_REGISTER_SUITE).
class SuiteRegistry {
 public:
  static SuiteRegistry& instance();
  int add(const std::string& name, SuiteFactory factory);
  /// Throws InputError listing the known suites.
  std::unique_ptr<Suite> create(const std::string& name) const;
  std::vector<std::string> names() const;

 private:
  std::vector<std::pair<std::string, SuiteFactory>> entries_;
};

#define OSIL_CONCAT_INNER(a, b) a##b
#define OSIL_CONCAT(a, b) OSIL_CONCAT_INNER(a, b)
/// One-line static registration of a suite class with a default constructor and a name() method.
#define OSIL_REGISTER_SUITE(Class, name)                           \
  static const int OSIL_CONCAT(osil_suite_registered_, __LINE__) = \
      ::osil::SuiteRegistry::instance().add(name, [] { return std::unique_ptr<::osil::Suite>(new Class()); })

}  // namespace osil
