// SPDX-License-Identifier: MIT
// Demos as tensors, and a group of them padded into one batch (the batches of every kit learner are grouped by demo:
// G demos, each with its M rows).
#pragma once

#include <torch/torch.h>

#include <vector>

#include "suites/core/demo.h"

namespace osil::ddt {

/// One demo's states [T, obs] and actions [T, act], copied from the Demo.
struct DemoTensors {
  torch::Tensor states, actions;
  DemoTensors() = default;
  DemoTensors(const Demo& d, int64_t obs_dim, int64_t act_dim)
      : states(torch::from_blob(const_cast<float*>(d.states.data()), {d.length, obs_dim}).clone()),
        actions(torch::from_blob(const_cast<float*>(d.actions.data()), {d.length, act_dim}).clone()) {}
};

/// Demo tensors of a group of demos, padded to the longest: states [G, L, obs], actions [G, L, act], pad [G, L]
/// (true on padding; undefined when no demo is padded).
struct DemoBatch {
  torch::Tensor states, actions, pad;
};

inline DemoBatch stack_demos(const std::vector<const DemoTensors*>& demos) {
  int64_t L = 0;
  for (const auto* d : demos) L = std::max(L, d->states.size(0));
  std::vector<torch::Tensor> s, a, p;
  bool any_pad = false;
  for (const auto* d : demos) {
    const int64_t T = d->states.size(0);
    s.push_back(torch::constant_pad_nd(d->states, {0, 0, 0, L - T}));
    a.push_back(torch::constant_pad_nd(d->actions, {0, 0, 0, L - T}));
    torch::Tensor pad = torch::zeros({L}, torch::kBool);
    if (T < L) pad.slice(0, T, L).fill_(true), any_pad = true;
    p.push_back(pad);
  }
  return {torch::stack(s), torch::stack(a), any_pad ? torch::stack(p) : torch::Tensor()};
}

}  // namespace osil::ddt
