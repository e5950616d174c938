// SPDX-License-Identifier: MIT
// Pictures of episodes with cairo, SVG or PNG by the output's extension: VPAM mazes with obstacles, rays and
// rollouts; MuJoCo tasks as end-effector and object paths.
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
  int ray_step = 0;        ///< Draw the rays at this rollout step (demo step without a learner).
  bool attention = false;  ///< Draw the imitator's attention over demo steps beside the rollout.
  std::string out;         ///< .svg or .png
  /// Diagnostics: where not empty, a CSV of the learner's action values along the rollout (Learner::q_values; a DDT
  /// training checkpoint): per step the observation, and Q of the policy's action, of standing still, of the
  /// nearest demo step's action and of the best of 32 probe moves (16 directions x 0.5 and 1 world unit), and the
  /// distance to the nearest demo state.
  std::string q_probe;
  /// MuJoCo suites: MuJoCo's own view of the scene, rendered offscreen (benchmark/render_scene.h): at each of these
  /// steps a PNG `<out stem>-scene-<step>.png` of the demo and, beside it, the rollout at the same step.
  std::vector<int> scene_steps;
  std::string video;                          ///< MuJoCo suites: the same, every step, as an MP4 (real time).
  int scene_width = 640, scene_height = 480;  ///< [pixels] of each view
};

/// Draws the request with the suite's renderer; returns a one-line summary of the episode. Throws InputError on bad
/// input (unknown suite, demo out of range, bad output path).
std::string render(const Suite& suite, const RenderRequest& request);
/// VPAM: the maze, the episode's obstacles, the demo path, start and goal, the rays at a step, the rollout.
std::string render_vpam(const Suite& suite, const RenderRequest& request);
/// MuJoCo suites: end-effector and object paths of the demo and the rollout, top and side views (benchmark/
/// render_mujoco.cc); with scene_steps or video, MuJoCo's rendered view of both as well.
std::string render_mujoco(const Suite& suite, const RenderRequest& request);

/// Learning curves (metrics::build_curves' document) as one panel per metric (benchmark/render_curves.cc); `out` is
/// .svg or .png, written atomically.
/// `title` replaces the generic first title line (e.g. the setting the curves are of).
void draw_curves(const json& curves, const std::string& out, const std::string& title = "");

}  // namespace osil
