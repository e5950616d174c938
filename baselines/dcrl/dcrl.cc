// SPDX-License-Identifier: MIT
// DCRL (Dance, Perez & Cachet, ICML 2021) as the DDT authors ran it (paper Sec. 5.2, App. D.2): a policy conditioned
// on the demonstration by an encoder-decoder transformer -- self-attention over the demo tokens, cross-attention
// from the current state -- trained by SAC on the task reward alone, in all of DDT's training setting (per-demo
// replay, demo rows in every batch, random starts along the demo with noise, the setting's disturbances).
//
// What makes it DCRL is the method preset (ddt/ddt_learner.cc, apply_method_preset): the `transformer` trunk for the
// actor and the critics (ddt/networks.h, Trunk::kTransformer), dot-product scores, `task_reward=task-authors`.
// Everything else -- sizes, batches, optimiser, environment steps, updates and evaluation at each budget -- is
// DDT's, and its training is the kit's SAC trainer (DdtLearner::train). docs/baselines.md has the choices.
#include "ddt/ddt_learner.h"

namespace osil::baselines {

class DcrlLearner : public ddt::DdtLearner {
 public:
  DcrlLearner() : DdtLearner(ddt::kDcrl) {}
};

}  // namespace osil::baselines

#ifndef OSIL_AS_PLUGIN
OSIL_REGISTER_LEARNER(osil::baselines::DcrlLearner, "dcrl",
                      "DCRL: encoder-decoder transformer over the demo + SAC on the task reward");
#else
// The same file built as an outside learner (tests/benchmark/cli_test.cc: a plugin on the kit, loaded with --plugin).
OSIL_DEFINE_PLUGIN {
  registry.add("dcrl-plugin", "DCRL built as a plugin on the trainer kit",
               [] { return std::unique_ptr<osil::Learner>(new osil::baselines::DcrlLearner()); });
}
#endif
