// SPDX-License-Identifier: MIT
// CbMRL, context-based meta-RL as the DDT authors ran it (paper Sec. 4.3, 5.2): a multi-layer GRU reads the
// demonstration's state-action tokens into a context vector z, taken at the demo's last real step; the policy acts
// on the current state (with the demo's goal row) and z. SAC on the task reward alone, in DDT's training setting.
//
// What makes it CbMRL is the method preset (ddt/ddt_learner.cc, apply_method_preset): the `gru` trunk for the actor
// and the critics (ddt/networks.h, Trunk::kGru: K GRU layers of width ff, z of width d), `task_reward=task-authors`.
// Everything else is DDT's at each budget; its training is the kit's SAC trainer. docs/baselines.md has the choices.
#include "ddt/ddt_learner.h"

namespace osil::baselines {

class CbmrlLearner : public ddt::DdtLearner {
 public:
  CbmrlLearner() : DdtLearner(ddt::kCbmrl) {}
};

OSIL_REGISTER_LEARNER(CbmrlLearner, "cbmrl", "CbMRL: GRU context of the demo + SAC on the task reward");

}  // namespace osil::baselines
