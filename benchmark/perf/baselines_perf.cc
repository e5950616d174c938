// SPDX-License-Identifier: MIT
// The learned baselines against DDT, in one binary: one update of each kit learner at each budget (dcrl and cbmrl:
// the SAC update on their trunks; trans4osil: one BC update), and each imitator's per-step action.
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include "baselines/trans4osil/trans4osil.h"
#include "ddt/ddt_learner.h"
#include "ddt/imitator.h"

namespace {

using namespace osil::ddt;

osil::TaskSpaces vpam_like_spaces() {
  osil::TaskSpaces spaces;
  spaces.observation.low.assign(10, 0.0f);
  spaces.observation.high.assign(10, 1.0f);
  spaces.action.low.assign(2, -1.0f);
  spaces.action.high.assign(2, 1.0f);
  return spaces;
}

// The preset of `budget` for `method`, as `run --learner <method> --budget <budget>` configures it.
DdtConfig method_config(Method method, const std::string& budget) {
  DdtConfig c = ddt_preset(budget, 10, 2);
  apply_method_preset(c, method);
  return c;
}

// One SAC update of ddt, dcrl or cbmrl at a budget: the preset's batch and demos per batch, demos of 40 steps.
void BM_KitSacUpdate(benchmark::State& state, Method method, const std::string& budget) {
  use_one_thread();
  retain_freed_memory();
  DdtLearner learner;
  const DdtConfig c = method_config(method, budget);
  learner.set_config(c);
  learner.setup(vpam_like_spaces());
  learner.prepare_synthetic(c.demos_per_batch, 40, 1);
  for (auto _ : state) learner.update_once();
}

// One BC update of trans4osil at a budget (the same batch and demos per batch).
void BM_Trans4osilUpdate(benchmark::State& state, const std::string& budget) {
  use_one_thread();
  retain_freed_memory();
  osil::baselines::Trans4osilLearner learner;
  learner.set_budget(osil::parse_budget(budget));
  learner.setup(vpam_like_spaces());
  learner.prepare_synthetic_bc(learner.ddt_config().demos_per_batch, 40, 1);
  for (auto _ : state) benchmark::DoNotOptimize(learner.bc_update_once());
}

#define OSIL_KIT_UPDATES(budget, iterations)                           \
  BENCHMARK_CAPTURE(BM_KitSacUpdate, ddt_##budget, kDdt, #budget)      \
      ->Unit(benchmark::kMillisecond)                                  \
      ->Iterations(iterations);                                        \
  BENCHMARK_CAPTURE(BM_KitSacUpdate, dcrl_##budget, kDcrl, #budget)    \
      ->Unit(benchmark::kMillisecond)                                  \
      ->Iterations(iterations);                                        \
  BENCHMARK_CAPTURE(BM_KitSacUpdate, cbmrl_##budget, kCbmrl, #budget)  \
      ->Unit(benchmark::kMillisecond)                                  \
      ->Iterations(iterations);                                        \
  BENCHMARK_CAPTURE(BM_Trans4osilUpdate, trans4osil_##budget, #budget) \
      ->Unit(benchmark::kMillisecond)                                  \
      ->Iterations(iterations)

OSIL_KIT_UPDATES(smoke, 50);
OSIL_KIT_UPDATES(quick, 30);
OSIL_KIT_UPDATES(standard, 30);
OSIL_KIT_UPDATES(paper, 3);

// An imitator's action for one observation, its demo (40 steps) encoded once: FastActor for ddt, the torch path
// for the transformer and GRU trunks.
void BM_KitImitatorStep(benchmark::State& state, Method method, const std::string& budget) {
  use_one_thread();
  retain_freed_memory();
  torch::manual_seed(0);
  const DdtConfig c = method_config(method, budget);
  Actor actor(c.actor);
  actor->eval();
  osil::Demo demo;
  demo.length = 40;
  const torch::Tensor s = torch::rand({40, 10}), a = torch::rand({40, 2}) * 2 - 1;
  demo.states.assign(s.data_ptr<float>(), s.data_ptr<float>() + s.numel());
  demo.actions.assign(a.data_ptr<float>(), a.data_ptr<float>() + a.numel());
  auto imitator = make_imitator(actor, demo, false);
  imitator->reset();
  float action[2];
  for (auto _ : state) {
    imitator->act(demo.state(7, 10), action);
    benchmark::DoNotOptimize(action[0]);
  }
}
BENCHMARK_CAPTURE(BM_KitImitatorStep, ddt_quick, kDdt, "quick")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_KitImitatorStep, dcrl_quick, kDcrl, "quick")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_KitImitatorStep, cbmrl_quick, kCbmrl, "quick")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_KitImitatorStep, ddt_paper, kDdt, "paper")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_KitImitatorStep, dcrl_paper, kDcrl, "paper")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_KitImitatorStep, cbmrl_paper, kCbmrl, "paper")->Unit(benchmark::kMicrosecond);

}  // namespace
