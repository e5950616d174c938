// SPDX-License-Identifier: MIT
#include "suites/mujoco/mj_tasks.h"

#include "suites/core/error.h"

namespace osil::mujoco {

std::shared_ptr<const MjTask> make_gym_task(const std::string& name, const TaskOptions& options);
std::shared_ptr<const MjTask> make_metaworld_task(const std::string& name, const TaskOptions& options);
std::shared_ptr<const MjTask> make_manipulation_task(const std::string& name, const TaskOptions& options);

std::shared_ptr<const MjTask> make_task(const std::string& name, const TaskOptions& options) {
  if (auto t = make_gym_task(name, options)) return t;
  if (auto t = make_metaworld_task(name, options)) return t;
  if (auto t = make_manipulation_task(name, options)) return t;
  std::vector<std::string> known = gym_task_names();
  for (const std::string& n : metaworld_task_names()) known.push_back(n);
  for (const std::string& n : manipulation_task_names()) known.push_back(n);
  throw InputError("unknown MuJoCo task '" + name + "'; expected one of: " + join(known));
}

}  // namespace osil::mujoco
