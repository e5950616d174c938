// SPDX-License-Identifier: MIT
// DDT's critic diagnostics on planar tasks (VPAM): the 32 probe moves that `render --q-probe` rates and that
// eval_policy=q-select chooses among, and the per-step CSV of the critics' values along a rollout.
#pragma once

#include <memory>
#include <vector>

#include "benchmark/learner.h"

namespace osil::ddt {

class DdtLearner;

/// 16 directions (k * 22.5 degrees from +x) at 0.5 world units, then the same 16 at 1 world unit; interleaved
/// (dx, dy), 64 floats.
std::vector<float> planar_probe_moves();

/// The q-probe of `learner` (critics loaded from a training checkpoint) on `demo`: per step the position, the
/// observation, and the min-over-twins Q of the policy's action, of standing still, of the nearest demo step's
/// action and of the best probe move, and the distance to the nearest demo state. Planar tasks only (2-d actions,
/// 2-d simulator state); throws InputError otherwise or without critics.
std::unique_ptr<StepProbe> make_q_probe(const DdtLearner& learner, const Demo& demo, const Box& observation);

}  // namespace osil::ddt
