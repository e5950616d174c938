// SPDX-License-Identifier: MIT
// DDT micro-benchmarks: actor latency with a cached demo, one SAC-style update at each preset, and the grouped
// attention against the authors' naive attention (keys and values tiled per query) in the same binary.
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include "ddt/ddt_learner.h"
#include "ddt/fast_actor.h"
#include "ddt/networks.h"

namespace {

using namespace osil::ddt;

NetDef paper_actor() {
  NetDef d;
  d.encoder_layers = 3;
  d.attention_layers = 6;
  return d;
}

// Actor action latency at paper size, demo of 40 steps cached (the imitator's per-step path).
void BM_DdtActorActCached(benchmark::State& state) {
  use_one_thread();
  retain_freed_memory();
  torch::manual_seed(0);
  Actor actor(paper_actor());
  c10::InferenceMode guard;
  const auto demo_s = torch::randn({1, 40, 10}), demo_a = torch::randn({1, 40, 2});
  const DemoMemory mem = actor->trunk->encode_demo(demo_s, demo_a, torch::Tensor());
  const auto obs = torch::randn({1, 1, 10});
  for (auto _ : state) benchmark::DoNotOptimize(actor->deterministic(obs, mem).data_ptr<float>());
}
BENCHMARK(BM_DdtActorActCached)->Unit(benchmark::kMicrosecond);

// The imitator's per-step path: the same actor on Eigen (FastActor), demo of 40 steps projected once.
void BM_DdtFastActorAct(benchmark::State& state) {
  use_one_thread();
  retain_freed_memory();
  torch::manual_seed(0);
  Actor actor(paper_actor());
  const auto demo_s = torch::randn({40, 10}), demo_a = torch::randn({40, 2});
  FastActor fast(*actor, demo_s.data_ptr<float>(), demo_a.data_ptr<float>(), 40);
  const auto obs = torch::randn({10});
  float a[2];
  for (auto _ : state) {
    fast.act(obs.data_ptr<float>(), a);
    benchmark::DoNotOptimize(a[0]);
  }
}
BENCHMARK(BM_DdtFastActorAct)->Unit(benchmark::kMicrosecond);

// Forward + backward of the actor trunk on a batch of G demos x M queries, grouped vs naive attention.
void trunk_fwd_bwd(benchmark::State& state, bool naive) {
  use_one_thread();
  retain_freed_memory();
  torch::manual_seed(0);
  const int64_t G = state.range(0), M = 256 / G, L = 40;
  DemoTransformer trunk(paper_actor());
  const auto obs = torch::randn({G, M, 10}), ds = torch::randn({G, L, 10}), da = torch::randn({G, L, 2});
  for (auto _ : state) {
    torch::Tensor out = naive ? trunk->forward_naive(obs, ds, da, torch::Tensor())
                              : trunk->forward(obs, trunk->encode_demo(ds, da, torch::Tensor()));
    out.sum().backward();
    for (auto& p : trunk->parameters()) p.mutable_grad().reset();
  }
}
void BM_DdtTrunkGrouped(benchmark::State& s) { trunk_fwd_bwd(s, false); }
void BM_DdtTrunkNaive(benchmark::State& s) { trunk_fwd_bwd(s, true); }
BENCHMARK(BM_DdtTrunkGrouped)->Arg(6)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DdtTrunkNaive)->Arg(6)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

namespace {

// One full SAC update (both critics, targets, actor, temperature), the batch's rows the benchmark's argument, demos of
// `demo_steps` steps (40 unless said), at each preset; `variant` changes the preset's configuration (an option's cost).
using ConfigVariant = void (*)(osil::ddt::DdtConfig&);
void BM_DdtSacUpdate(benchmark::State& state, const std::string& preset, int demos_per_batch,
                     ConfigVariant variant = nullptr, int demo_steps = 40, int obs_dim = 10, int act_dim = 2) {
  use_one_thread();
  retain_freed_memory();
  osil::ddt::DdtLearner learner;
  osil::ddt::DdtConfig c = osil::ddt::ddt_preset(preset, obs_dim, act_dim);
  if (variant) variant(c);
  c.batch = state.range(0);
  c.demos_per_batch = demos_per_batch;
  learner.set_config(c);
  osil::TaskSpaces spaces;
  spaces.observation.low.assign(static_cast<size_t>(obs_dim), 0.0f);
  spaces.observation.high.assign(static_cast<size_t>(obs_dim), 1.0f);
  spaces.action.low.assign(static_cast<size_t>(act_dim), -1.0f);
  spaces.action.high.assign(static_cast<size_t>(act_dim), 1.0f);
  learner.setup(spaces);
  learner.prepare_synthetic(demos_per_batch, demo_steps, 1);
  for (auto _ : state) learner.update_once();
}
BENCHMARK_CAPTURE(BM_DdtSacUpdate, paper_6demos, std::string("paper"), 6)
    ->Arg(256)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK_CAPTURE(BM_DdtSacUpdate, paper_1demo, std::string("paper"), 1)
    ->Arg(256)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);
// The paper size at the authors' row counts and demo length, for a like-for-like comparison with their update:
// 256 rows per task plus its demo rows (298 per task, 1,788 at 6 tasks; 512 at 1) and demos of 60 steps.
BENCHMARK_CAPTURE(BM_DdtSacUpdate, paper_6demos_authors_rows, std::string("paper"), 6, nullptr, 60)
    ->Arg(1788)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_DdtSacUpdate, paper_1demo_authors_rows, std::string("paper"), 1, nullptr, 60)
    ->Arg(512)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_DdtSacUpdate, standard, std::string("standard"), 8)
    ->Arg(256)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10);
// The standard preset with the authors' dropout (dropout=0.1): the masks' cost.
BENCHMARK_CAPTURE(BM_DdtSacUpdate, standard_dropout, std::string("standard"), 8,
                  [](osil::ddt::DdtConfig& c) { c.actor.dropout = c.critic.dropout = 0.1; })
    ->Arg(256)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10);
// The standard preset with two self-attention layers over the critic's value tokens (critic_value_attention=2).
BENCHMARK_CAPTURE(BM_DdtSacUpdate, standard_critic_value_attention, std::string("standard"), 8,
                  [](osil::ddt::DdtConfig& c) { c.critic.value_attention_layers = 2; })
    ->Arg(256)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10);
BENCHMARK_CAPTURE(BM_DdtSacUpdate, quick, std::string("quick"), 4)
    ->Arg(64)
    ->Arg(128)
    ->Arg(256)
    ->Arg(512)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(20);
// The quick preset at the Meta-World-like tasks' shapes: 39 observation and 4 action dimensions, demos of 150 steps
// (the horizon; the longest demo of a batch sets its padded length).
BENCHMARK_CAPTURE(BM_DdtSacUpdate, quick_metaworld, std::string("quick"), 4, nullptr, 150, 39, 4)
    ->Arg(256)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10);
// The same with demos of 100 steps (Pusher's horizon; 23 observation and 7 action dimensions).
BENCHMARK_CAPTURE(BM_DdtSacUpdate, quick_pusher, std::string("quick"), 4, nullptr, 100, 23, 7)
    ->Arg(256)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10);
// The quick preset with critic_trunk=separate (the presets share the twin critics' trunk).
BENCHMARK_CAPTURE(BM_DdtSacUpdate, quick_separate_critic_trunks, std::string("quick"), 4,
                  [](osil::ddt::DdtConfig& c) { c.critic.shared_trunk = false; })
    ->Arg(256)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(20);
BENCHMARK_CAPTURE(BM_DdtSacUpdate, smoke, std::string("smoke"), 4)
    ->Arg(256)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(50);

}  // namespace
