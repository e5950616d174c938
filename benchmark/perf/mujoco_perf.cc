// SPDX-License-Identifier: MIT
// MuJoCo suites (gymnasium, metaworld, manipulation): raw mj_step x frame skip on the bundled models against the
// env's step (action clipping, mapping, observation, success, failure check, disturbance hook) in the same binary
// (goal: env <= 1.1x raw), reset, and expert demo generation. Controls are random and the same in both; one mjData on a shared mjModel.
#include <benchmark/benchmark.h>

#include "suites/core/rng.h"
#include "suites/mujoco/mj_suite.h"

namespace {

using osil::Rng;
using namespace osil::mujoco;

// One episode of random actions in the action space, from a fixed variant's start: both loops below run it.
struct RandomEpisode {
  std::unique_ptr<MjEnv> env;
  MjEnv::Snapshot start;
  std::vector<std::vector<float>> actions;
};

RandomEpisode random_episode(const char* task_name) {
  const auto task = make_task(task_name);
  RandomEpisode e;
  e.env = std::make_unique<MjEnv>(task, false);
  Rng rng(1);
  e.env->reset_variant(task->sample_variant(rng), 1, false);
  e.start = e.env->save();
  const osil::Box& space = task->def().act_space;
  e.actions.assign(static_cast<size_t>(task->def().horizon), std::vector<float>(space.dim()));
  for (auto& a : e.actions)
    for (size_t i = 0; i < a.size(); ++i) a[i] = static_cast<float>(rng.uniform(space.low[i], space.high[i]));
  return e;
}

// The raw loop: the env's own ctrl and mocap targets for that episode, recorded once, replayed with nothing but
// mj_step x frame skip: what any MuJoCo env must pay.
void raw_steps(benchmark::State& state, const char* task_name) {
  RandomEpisode e = random_episode(task_name);
  const mjModel& m = e.env->model();
  std::vector<std::vector<double>> ctrl, mocap;
  for (const auto& a : e.actions) {
    e.env->step(a.data());
    ctrl.emplace_back(e.env->data().ctrl, e.env->data().ctrl + m.nu);
    mocap.emplace_back(e.env->data().mocap_pos, e.env->data().mocap_pos + 3 * m.nmocap);
  }
  auto d = make_data(m);
  set_full_state(m, e.start.sim.data(), *d);
  const int frame_skip = e.env->task().def().frame_skip;
  size_t t = 0;
  for (auto _ : state) {
    std::copy(ctrl[t].begin(), ctrl[t].end(), d->ctrl);
    std::copy(mocap[t].begin(), mocap[t].end(), d->mocap_pos);
    for (int k = 0; k < frame_skip; ++k) mj_step(&m, d.get());
    if (++t == ctrl.size()) {
      t = 0;
      set_full_state(m, e.start.sim.data(), *d);
    }
  }
  state.SetItemsProcessed(state.iterations());  // env steps
}

// The env on the same episode, restored to the same start at the horizon.
void env_steps(benchmark::State& state, const char* task_name) {
  RandomEpisode e = random_episode(task_name);
  size_t t = 0;
  for (auto _ : state) {
    const osil::StepResult& r = e.env->step(e.actions[t].data());
    benchmark::DoNotOptimize(r.obs);
    if (++t == e.actions.size()) {
      t = 0;
      e.env->restore(e.start);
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
OSIL_MJ_BENCH(Grasp, "grasp");
OSIL_MJ_BENCH(Stack, "stack");
OSIL_MJ_BENCH(Collect, "collect");

}  // namespace
