// SPDX-License-Identifier: MIT
// MuJoCo baselines: raw mj_step x frame skip on the bundled models, with random controls, one mjData on a shared
// mjModel. The MuJoCo envs (issue 4) are to be measured against these in the same binary (goal: <= 1.1x).
#include <benchmark/benchmark.h>

#include <random>

#include "suites/mujoco/mj_model.h"

namespace {

void raw_steps(benchmark::State& state, const char* model_name, int frame_skip) {
  const osil::mujoco::ModelPtr m = osil::mujoco::bundled_model(model_name);
  auto d = osil::mujoco::make_data(*m);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int steps = 0;
  for (auto _ : state) {
    for (int i = 0; i < m->nu; ++i) d->ctrl[i] = u(rng) * m->actuator_ctrlrange[2 * i + 1];
    for (int k = 0; k < frame_skip; ++k) mj_step(m.get(), d.get());
    if (++steps % 100 == 0) mj_resetData(m.get(), d.get());
  }
  state.SetItemsProcessed(state.iterations());  // env steps
}

void BM_MjRawReacher(benchmark::State& s) { raw_steps(s, "reacher", 2); }  // Reacher-v5: frame skip 2
void BM_MjRawPusher(benchmark::State& s) { raw_steps(s, "pusher", 5); }    // Pusher-v5: frame skip 5
BENCHMARK(BM_MjRawReacher)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MjRawPusher)->Unit(benchmark::kMicrosecond);

}  // namespace
