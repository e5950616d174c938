// SPDX-License-Identifier: MIT
// Pictures of VPAM episodes with cairo: the maze, the episode's obstacles, the demo path, start and goal, the rays
// at a chosen step, and a learner's rollout. SVG or PNG by the output's extension.
#pragma once

#include <string>

#include "benchmark/learner.h"

namespace osil {

struct RenderRequest {
  std::string setting;
  const Dataset* dataset = nullptr;
  int demo = 0;
  const Learner* learner = nullptr;  ///< Null: draw the demo only.
  int run_seed = 0;                  ///< With the demo's split and `episode`, picks the evaluated episode.
  int episode = 0;
  int ray_step = 0;  ///< Draw the rays at this rollout step (demo step without a learner).
  bool attention = false;  ///< Draw the imitator's attention over demo steps beside the rollout.
  std::string out;         ///< .svg or .png
};

/// Returns a one-line summary of the episode (outcome, steps, obstacles). Throws InputError on bad input.
std::string render_vpam(const Suite& suite, const RenderRequest& request);

}  // namespace osil
