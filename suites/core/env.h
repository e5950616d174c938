// SPDX-License-Identifier: MIT
// The environment interface, with Gymnasium's semantics: `terminated` is a terminal state of the MDP (success or
// death; do not bootstrap), `truncated` is the time limit (bootstrap).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "suites/core/demo.h"
#include "suites/core/space.h"

namespace osil {

/// How an episode starts. The disturbance (VPAM: obstacles on the demo path) is drawn from `seed` alone, so two
/// learners given the same spec face the same world (common random numbers).
struct EpisodeSpec {
  const Demo* demo = nullptr;  ///< The task's demonstration (defines the variant; disturbances may use its path).
  int start_step = 0;          ///< Start at this demo step (trainers may start anywhere).
  double start_noise = -1.0;   ///< Half-width of the uniform start noise per coordinate; < 0: the setting's.
  uint64_t seed = 0;
  bool disturb = true;  ///< Apply the setting's disturbance (false: the world exactly as demonstrated).
};

struct StepInfo {
  bool success = false;
  bool failure = false;  ///< Death / collision / task failure.
  /// The simulator blew up (MuJoCo: a NaN, Inf or huge value in qpos, qvel or qacc) and the episode cannot go on;
  /// it ends as a failure. The env's fault or the policy's, never a success.
  bool unstable = false;
  int disturbances = 0;  ///< Disturbances applied so far in this episode (VPAM: obstacles placed).
};

struct StepResult {
  const float* obs = nullptr;  ///< Valid until the next call to reset or step.
  double reward = 0.0;         ///< Task reward R_omega only (learners build their own shaping).
  bool terminated = false;
  bool truncated = false;
  StepInfo info;
};

class Env {
 public:
  virtual ~Env() = default;
  virtual const Box& observation_space() const = 0;
  virtual const Box& action_space() const = 0;
  virtual int horizon() const = 0;
  /// Starts an episode; returns the first observation (valid until the next reset or step).
  virtual const float* reset(const EpisodeSpec& spec) = 0;
  /// Applies an action of action_space().dim() floats.
  virtual const StepResult& step(const float* action) = 0;
  /// Disturbances placed at reset (VPAM: obstacles), for records and rendering.
  virtual int disturbances() const = 0;
  /// Where the disturbances placed at reset sit along the demo, as demo steps, for trainers' diagnostics (VPAM: an
  /// obstacle of step i lies across the demo path between demo states i+1 and i+3, so reaching state i+3 passes
  /// it). Empty where an env cannot locate its disturbances on the demo.
  virtual const std::vector<int>& disturbance_steps() const {
    static const std::vector<int> none;
    return none;
  }
  /// The simulator state in the layout of Demo::sim_states (VPAM: x, y [world units]); learners may use it for
  /// training signals (DDT's OSIL reward measures distances in it), never as an observation.
  virtual size_t sim_dim() const = 0;
  virtual void sim_state(double* out) const = 0;
};

}  // namespace osil
