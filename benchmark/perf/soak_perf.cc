// SPDX-License-Identifier: MIT
// Soak: a long run must stay as fast and as small as a short one. Each suite's envs (one per setting, made by the
// suite as the harness makes them) run a million steps of random actions in the action space, episodes cycling
// through the settings and the smoke dataset's seen demos, disturbances on. The million steps are cut into 20
// windows; the counters give each window's time per step (resets included) and the process's resident memory at
// its end, so growth shows as last/first > 1.
//   ./osil-bench bench --benchmark_filter=BM_Soak
// BM_SoakResets is the reset-heavy variant: a million resets with one step after each (VPAM, whose reset rebuilds
// the obstacles in the Box2D world; MuJoCo's resets are covered by BM_SoakSteps' episode starts).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "suites/core/rng.h"
#include "suites/core/suite.h"

namespace {

using namespace osil;

/// Resident set size of this process, in MiB (/proc/self/statm's second field, in pages).
double resident_mib() {
  long pages_total = 0, pages_resident = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages_total, &pages_resident) != 2) pages_resident = 0;
    std::fclose(f);
  }
  return static_cast<double>(pages_resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

struct SoakEnv {
  Dataset dataset;
  std::vector<const Demo*> demos;
  std::unique_ptr<Env> env;
};

/// Runs `total_steps` env steps over every setting of `suite_name`; an episode ends at termination, truncation or
/// after `max_episode_steps` steps. Reports per-window µs/step and MiB.
void soak(benchmark::State& state, const char* suite_name, int64_t total_steps, int max_episode_steps) {
  const auto suite = SuiteRegistry::instance().create(suite_name);
  std::vector<std::unique_ptr<SoakEnv>> envs;  // not moved once made: an env may keep a reference to its dataset
  for (const auto& s : suite->settings()) {
    auto e = std::make_unique<SoakEnv>();
    e->dataset = suite->generate_dataset(s.name, 0, "smoke");
    e->demos = e->dataset.split("seen");
    e->env = suite->make_env(s.name, e->dataset);
    envs.push_back(std::move(e));
  }
  constexpr int kWindows = 20;
  const int64_t window_steps = total_steps / kWindows;
  std::vector<double> us_per_step(kWindows), mib(kWindows);
  int64_t resets = 0, disturbances = 0;
  for (auto _ : state) {
    Rng rng(7);
    size_t episode = 0;
    int t = 0;
    SoakEnv* e = envs[0].get();
    std::vector<float> action;
    auto start_episode = [&] {
      e = envs[episode % envs.size()].get();
      const Demo* demo = e->demos[(episode / envs.size()) % e->demos.size()];
      e->env->reset(EpisodeSpec{demo, 0, -1.0, episode});
      action.resize(e->env->action_space().dim());
      ++episode;
      ++resets;
      t = 0;
    };
    start_episode();
    for (int w = 0; w < kWindows; ++w) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int64_t i = 0; i < window_steps; ++i) {
        const Box& space = e->env->action_space();
        for (size_t k = 0; k < action.size(); ++k)
          action[k] = static_cast<float>(rng.uniform(space.low[k], space.high[k]));
        const StepResult& r = e->env->step(action.data());
        benchmark::DoNotOptimize(r.obs[0]);
        if (r.terminated || r.truncated || ++t >= max_episode_steps) {
          disturbances += e->env->disturbances();
          start_episode();
        }
      }
      const std::chrono::duration<double, std::micro> dt = std::chrono::steady_clock::now() - t0;
      us_per_step[w] = dt.count() / static_cast<double>(window_steps);
      mib[w] = resident_mib();
    }
  }
  std::vector<double> sorted = us_per_step;
  std::sort(sorted.begin(), sorted.end());
  state.counters["steps"] = static_cast<double>(window_steps * kWindows);
  state.counters["resets"] = static_cast<double>(resets);
  state.counters["disturbances"] = static_cast<double>(disturbances);
  state.counters["us_first"] = us_per_step.front();
  state.counters["us_last"] = us_per_step.back();
  state.counters["us_median"] = sorted[kWindows / 2];
  state.counters["us_max"] = sorted.back();
  state.counters["last_over_first"] = us_per_step.back() / us_per_step.front();
  state.counters["MiB_first"] = mib.front();
  state.counters["MiB_last"] = mib.back();
}

constexpr int64_t kMillion = 1000000;
constexpr int kWholeEpisodes = 1 << 30;

void BM_SoakSteps(benchmark::State& state, const char* suite) { soak(state, suite, kMillion, kWholeEpisodes); }
void BM_SoakResets(benchmark::State& state, const char* suite) { soak(state, suite, kMillion, 1); }

BENCHMARK_CAPTURE(BM_SoakSteps, vpam, "vpam")->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_SoakResets, vpam, "vpam")->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_SoakSteps, gymnasium, "gymnasium")->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_SoakSteps, metaworld, "metaworld")->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_SoakSteps, manipulation, "manipulation")->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
