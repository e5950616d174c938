// SPDX-License-Identifier: MIT
// The MuJoCo suites: "gymnasium" (reacher, pusher) and "metaworld" (shelf-place, peg-insert-side, pick-place-hole,
// sweep). Settings are "<task>/no-disturbance" or "<task>/disturbance", optionally followed by ":key=value,..."
// overrides (horizon, start_noise, demos, seen).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "suites/core/suite.h"
#include "suites/mujoco/mj_tasks.h"

namespace osil::mujoco {

struct MjSetting {
  std::string name;  ///< The full setting string.
  std::string task;
  bool disturb = false;
  TaskOptions options;
  int demos = 300;  ///< The paper's demos per dataset: 300, of which 60 seen and 240 new_demo.
  int seen = 60;
  int val = 60;  ///< Validation demos (val_demo), drawn like the new_demo ones and appended after the 300.
  json to_json(const MjTask& task) const;
};

class MjSuite : public Suite {
 public:
  /// `family`: "gymnasium" or "metaworld".
  explicit MjSuite(std::string family);
  std::string name() const override { return family_; }
  std::string description() const override;
  std::vector<SettingInfo> settings() const override;
  json success_definition() const override;
  json setting_config(const std::string& setting) const override;
  Dataset generate_dataset(const std::string& setting, uint64_t seed, const std::string& scale) const override;
  void validate_dataset(const Dataset& d, const std::string& setting) const override;
  std::unique_ptr<Env> make_env(const std::string& setting, const Dataset& d) const override;
  json expert_report(const std::string& setting, int variants, uint64_t dataset_seed) const override;
  std::string domain() const override { return "robotics"; }

  /// Parses a setting of this suite; throws InputError naming the bad part.
  MjSetting parse(const std::string& setting) const;
  const std::vector<std::string>& tasks() const { return tasks_; }

 private:
  std::string family_;
  std::vector<std::string> tasks_;
};

/// Records one expert demonstration of a variant (no disturbance). Returns false when the expert failed.
bool record_expert_demo(MjEnv& env, const std::vector<double>& params, uint64_t seed, Demo& out);

/// Runs the expert on one variant from a fresh start; `disturb` applies the env's disturbance when it has one.
/// With `record`, the episode is written into it as a demo. Returns whether the episode succeeded.
bool run_expert_episode(MjEnv& env, const std::vector<double>& params, uint64_t seed, bool disturb,
                        Demo* record = nullptr);

}  // namespace osil::mujoco
