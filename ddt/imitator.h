// SPDX-License-Identifier: MIT
// The imitator of a kit actor on one demo: the demo is encoded once, each step runs only the per-step path.
#pragma once

#include <memory>

#include "benchmark/learner.h"
#include "ddt/networks.h"

namespace osil::ddt {

/// The deterministic action scale * tanh(mu), or (sample) a policy sample whose noise is seeded per demo and
/// episode. The demonstration transformer runs on FastActor (Eigen); the other trunks on the torch path.
std::unique_ptr<Imitator> make_imitator(const Actor& actor, const Demo& demo, bool sample);

/// One demo as a batch of one group for `trunk`: states [1, T, obs], actions [1, T, act], no padding, no gradients.
DemoMemory encode_one_demo(DemoTransformerImpl& trunk, const Demo& demo);

}  // namespace osil::ddt
