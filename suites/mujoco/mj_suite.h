// SPDX-License-Identifier: MIT
// The MuJoCo suites: "gymnasium" (reacher, pusher) and "metaworld" (shelf-place, peg-insert-side, pick-place-hole,
// sweep), whose settings are "<task>/no-disturbance" or "<task>/disturbance", and "manipulation" (grasp, stack,
// collect), whose settings are its tasks and "multi-task" (the three in one dataset). Any setting may be followed by
// ":key=value,..." overrides (horizon, start_noise, demos, seen, val).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "suites/core/suite.h"
#include "suites/mujoco/mj_tasks.h"

namespace osil::mujoco {

struct MjSetting {
  std::string name;                ///< The full setting string.
  std::string task;                ///< The task, or "multi-task".
  std::vector<std::string> tasks;  ///< The tasks whose demos the dataset holds: the one task, or all three.
  bool disturb = false;
  TaskOptions options;
  int demos = 300;  ///< Demos per task: the paper's 300 (60 seen, 240 new_demo); multi-task 100 (20 seen, 80 new).
  int seen = 60;
  int val = 60;  ///< Validation demos (val_demo) per task, drawn like the new_demo ones and appended after them.
  bool multi() const { return tasks.size() > 1; }
  json to_json() const;
};

/// The manipulation suite's multi-task setting: one env per task, the demo's world (its task index) choosing which
/// one an episode runs in. Every task has the same observation and action layout.
class MultiTaskEnv : public Env {
 public:
  explicit MultiTaskEnv(std::vector<std::unique_ptr<MjEnv>> envs);
  const Box& observation_space() const override { return obs_space_; }
  const Box& action_space() const override { return envs_[0]->action_space(); }
  int horizon() const override { return horizon_; }
  const float* reset(const EpisodeSpec& spec) override;
  const StepResult& step(const float* action) override { return current_->step(action); }
  int disturbances() const override { return current_->disturbances(); }
  size_t sim_dim() const override { return envs_[0]->sim_dim(); }
  void sim_state(double* out) const override { current_->sim_state(out); }
  /// The env of task `world` (the demo's Variant::world); throws InputError when there is no such task.
  MjEnv& task_env(int world);

 private:
  std::vector<std::unique_ptr<MjEnv>> envs_;
  MjEnv* current_;
  Box obs_space_;
  int horizon_ = 0;
};

class MjSuite : public Suite {
 public:
  /// `family`: "gymnasium", "metaworld" or "manipulation".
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
  /// "robotics"; "manipulation" for the desk tasks, whose episodes can fail (a learner's death reward applies).
  std::string domain() const override { return family_ == "manipulation" ? "manipulation" : "robotics"; }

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
