// SPDX-License-Identifier: MIT
// MuJoCo suites: raw mj_step x frame skip on the bundled models against the env's step (action clipping, mapping,
// observation, success, disturbance hook) in the same binary (goal: env <= 1.1x raw), reset, and expert demo
// generation. Controls are random and the same in both; one mjData on a shared mjModel.
#include <benchmark/benchmark.h>

#include "suites/core/rng.h"
#include "suites/mujoco/mj_suite.h"

namespace {

using osil::Rng;
using namespace osil::mujoco;

// The raw loop: the same trajectories as env_steps below (the env's own ctrl and mocap targets, recorded from one
// episode of random actions), replayed with nothing but mj_step x frame skip: what any MuJoCo env must pay.
void raw_steps(benchmark::State& state, const char* task_name) {
  const auto task = make_task(task_name);
  MjEnv env(task, false);
  Rng rng(1);
  const std::vector<double> params = task->sample_variant(rng);
  env.reset_variant(params, 1, false);
  const MjEnv::Snapshot start = env.save();
  const mjModel& m = env.model();
  std::vector<std::vector<double>> ctrl, mocap;
  const osil::Box& space = task->def().act_space;
  std::vector<float> a(space.dim());
  for (int t = 0; t < task->def().horizon; ++t) {
    for (size_t i = 0; i < a.size(); ++i) a[i] = static_cast<float>(rng.uniform(space.low[i], space.high[i]));
    env.step(a.data());
    ctrl.emplace_back(env.data().ctrl, env.data().ctrl + m.nu);
    mocap.emplace_back(env.data().mocap_pos, env.data().mocap_pos + 3 * m.nmocap);
  }
  auto d = make_data(m);
  set_full_state(m, start.sim.data(), *d);
  const int frame_skip = task->def().frame_skip;
  size_t t = 0;
  for (auto _ : state) {
    std::copy(ctrl[t].begin(), ctrl[t].end(), d->ctrl);
    std::copy(mocap[t].begin(), mocap[t].end(), d->mocap_pos);
    for (int k = 0; k < frame_skip; ++k) mj_step(&m, d.get());
    if (++t == ctrl.size()) {
      t = 0;
      set_full_state(m, start.sim.data(), *d);
    }
  }
  state.SetItemsProcessed(state.iterations());  // env steps
}

// The env on the same episode of random actions, restored to the same start at the horizon.
void env_steps(benchmark::State& state, const char* task_name) {
  const auto task = make_task(task_name);
  MjEnv env(task, false);
  Rng rng(1);
  const std::vector<double> params = task->sample_variant(rng);
  env.reset_variant(params, 1, false);
  const MjEnv::Snapshot start = env.save();
  const osil::Box& space = task->def().act_space;
  std::vector<std::vector<float>> actions(static_cast<size_t>(task->def().horizon), std::vector<float>(space.dim()));
  for (auto& a : actions)
    for (size_t i = 0; i < a.size(); ++i) a[i] = static_cast<float>(rng.uniform(space.low[i], space.high[i]));
  size_t t = 0;
  for (auto _ : state) {
    const osil::StepResult& r = env.step(actions[t].data());
    benchmark::DoNotOptimize(r.obs);
    if (++t == actions.size()) {
      t = 0;
      env.restore(start);
    }
  }
  state.SetItemsProcessed(state.iterations());
}

void env_reset(benchmark::State& state, const char* task_name) {
  const auto task = make_task(task_name);
  MjEnv env(task, false);
  Rng rng(1);
  const std::vector<double> params = task->sample_variant(rng);
  uint64_t seed = 0;
  for (auto _ : state) benchmark::DoNotOptimize(env.reset_variant(params, ++seed, false));
}

// One expert demonstration, recorded with its full simulator states (what dataset generation costs per demo).
void expert_demo(benchmark::State& state, const char* task_name) {
  const auto task = make_task(task_name);
  MjEnv env(task, false);
  uint64_t seed = 0;
  for (auto _ : state) {
    osil::Demo demo;
    Rng rng(++seed);
    benchmark::DoNotOptimize(record_expert_demo(env, task->sample_variant(rng), seed, demo));
  }
}

#define OSIL_MJ_BENCH(Name, task)                                           \
  void BM_MjRaw##Name(benchmark::State& s) { raw_steps(s, task); }          \
  void BM_MjEnv##Name(benchmark::State& s) { env_steps(s, task); }          \
  void BM_MjReset##Name(benchmark::State& s) { env_reset(s, task); }        \
  void BM_MjExpertDemo##Name(benchmark::State& s) { expert_demo(s, task); } \
  BENCHMARK(BM_MjRaw##Name)->Unit(benchmark::kMicrosecond);                 \
  BENCHMARK(BM_MjEnv##Name)->Unit(benchmark::kMicrosecond);                 \
  BENCHMARK(BM_MjReset##Name)->Unit(benchmark::kMicrosecond);               \
  BENCHMARK(BM_MjExpertDemo##Name)->Unit(benchmark::kMillisecond)

OSIL_MJ_BENCH(Reacher, "reacher");
OSIL_MJ_BENCH(Pusher, "pusher");
OSIL_MJ_BENCH(ShelfPlace, "shelf-place");
OSIL_MJ_BENCH(PegInsertSide, "peg-insert-side");
OSIL_MJ_BENCH(PickPlaceHole, "pick-place-hole");
OSIL_MJ_BENCH(Sweep, "sweep");

}  // namespace
