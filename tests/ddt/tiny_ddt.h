// SPDX-License-Identifier: MIT
// A tiny DDT (seconds to train on a VPAM smoke dataset): the learner tests' and the checkpoint fuzz target's.
#pragma once

#include <cstdint>

#include "ddt/ddt_learner.h"

namespace osil::ddt {

inline DdtConfig tiny_ddt(int64_t env_steps) {
  DdtConfig c = ddt_preset("smoke", 10, 2);
  c.actor.d_model = c.critic.d_model = 16;
  c.actor.ff = c.critic.ff = 32;
  c.actor.encoder_layers = c.critic.encoder_layers = 1;
  c.env_steps = env_steps;
  c.warmup_steps = 50;
  c.updates_per_step = 0.25;
  c.batch = 32;
  c.demos_per_batch = 2;
  c.num_envs = 2;
  c.eval_every_rounds = 0;
  c.checkpoint_every_s = 1e9;
  return c;
}

}  // namespace osil::ddt
