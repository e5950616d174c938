// SPDX-License-Identifier: MIT
// The MuJoCo tasks: Gymnasium's Reacher and Pusher (v5 semantics), the Meta-World-like gripper tasks and the
// manipulation suite's desk tasks.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "suites/mujoco/mj_env.h"

namespace osil::mujoco {

/// Options a setting may override (":key=value"); < 0 keeps the task's default.
struct TaskOptions {
  int horizon = -1;             ///< Env steps before truncation.
  double start_noise = -1;      ///< Start perturbation at evaluation (task unit).
  int random_action_max = -1;   ///< Sweep: most random-action replacements per episode; < 0: no limit (the paper).
  double random_action_p = -1;  ///< Sweep: probability per step of a random action; < 0: the paper's 0.5.
  std::string sweep_style;      ///< Sweep: "carry" (Meta-World's task and script, the default) or "push".
  double shift = -1;            ///< Manipulation: the objects' common xy offset at reset, up to this [m]; <= 0 none.
};

std::vector<std::string> gym_task_names();        ///< reacher, pusher
std::vector<std::string> metaworld_task_names();  ///< shelf-place, peg-insert-side, pick-place-hole, sweep
std::vector<std::string> manipulation_task_names();  ///< grasp, stack, collect

/// Throws InputError listing the known tasks.
std::shared_ptr<const MjTask> make_task(const std::string& name, const TaskOptions& options = {});

}  // namespace osil::mujoco
