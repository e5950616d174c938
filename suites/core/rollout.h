// SPDX-License-Identifier: MIT
// The one episode loop: reset, then act and step until the env ends the episode (or the caller stops it). The
// runner's evaluation, the learners' learning curves and demo replays, and the renderers all run their episodes
// through it.
#pragma once

#include <functional>

#include "suites/core/env.h"

namespace osil {

struct EpisodeOutcome {
  int steps = 0;
  double ret = 0;                 ///< Sum of the task rewards.
  bool success = false;           ///< The last step's info.success.
  bool death = false;             ///< The last step's info.failure.
  bool unstable = false;          ///< The last step's info.unstable (also a death).
  bool timeout = false;           ///< Truncated without termination.
  bool stopped = false;           ///< Ended by the caller (on_step returned false) before the env ended it.
  int disturbances_at_reset = 0;  ///< env.disturbances() right after reset (VPAM: the obstacles placed).
  int disturbances = 0;           ///< The last step's info.disturbances (MuJoCo: drops, pushes, random actions).
};

/// Chooses the action (action_space().dim() floats) for an observation.
using ActFn = std::function<void(const float* obs, float* action)>;
/// Sees each step: the observation the action was chosen on, the action, and the result. false stops the episode.
using StepFn = std::function<bool(const float* obs, const float* action, const StepResult& result)>;

/// One episode from env.reset(spec) to termination, truncation or a false from on_step.
inline EpisodeOutcome run_episode(Env& env, const EpisodeSpec& spec, const ActFn& act, const StepFn& on_step = {}) {
  EpisodeOutcome out;
  const float* first = env.reset(spec);
  out.disturbances_at_reset = env.disturbances();
  const size_t od = env.observation_space().dim();
  std::vector<float> obs(first, first + od), action(env.action_space().dim(), 0.0f);
  while (true) {
    act(obs.data(), action.data());
    const StepResult& r = env.step(action.data());
    ++out.steps;
    out.ret += r.reward;
    const bool ended = r.terminated || r.truncated;
    out.success = r.info.success;
    out.death = r.info.failure;
    out.unstable = r.info.unstable;
    out.timeout = !r.terminated && r.truncated;
    out.disturbances = r.info.disturbances;
    const bool go_on = on_step ? on_step(obs.data(), action.data(), r) : true;
    if (ended) return out;
    if (!go_on) {
      out.stopped = true;
      return out;
    }
    obs.assign(r.obs, r.obs + od);  // r.obs is valid until the next step: keep the copy the next action is chosen on
  }
}

}  // namespace osil
