// SPDX-License-Identifier: MIT
// VPAM micro-benchmarks (Google Benchmark). The env step is compared with the raw Box2D ray casts it is made of,
// measured in the same binary on the same map: 8 view rays + 1 sweep = 9 casts.
//   build/osil_perf --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <box2d/box2d.h>

#include "suites/core/rng.h"
#include "suites/vpam/vpam_suite.h"

namespace {

using namespace osil;
using namespace osil::vpam;

struct Fixture {
  VpamConfig config = parse_setting("single-map/obstacles/coords");
  Dataset dataset = vpam::generate_dataset(config, 0, "full");
  std::unique_ptr<Env> env = std::make_unique<VpamEnv>(config, maps_from_json(dataset.worlds, "perf"));
  static Fixture& get() {
    static Fixture f;
    return f;
  }
};

// Random actions that mostly follow the demo so episodes last; the episode restarts when it ends.
void BM_VpamEnvStep(benchmark::State& state) {
  Fixture& f = Fixture::get();
  const auto seen = f.dataset.split("seen");
  Rng rng(1);
  size_t demo_i = 0;
  uint64_t episode = 0;
  int t = 0;
  const Demo* demo = seen[0];
  EpisodeSpec spec{demo, 0, 0.1, 0};
  f.env->reset(spec);
  int obstacles = 0, resets = 0;
  float action[2];
  for (auto _ : state) {
    const float* a = demo->action(std::min(t, demo->length - 1), 2);
    action[0] = a[0] + static_cast<float>(rng.uniform(-0.05, 0.05));
    action[1] = a[1] + static_cast<float>(rng.uniform(-0.05, 0.05));
    const StepResult& r = f.env->step(action);
    benchmark::DoNotOptimize(r.obs[0]);
    ++t;
    if (r.terminated || r.truncated) {
      state.PauseTiming();
      demo = seen[++demo_i % seen.size()];
      spec = EpisodeSpec{demo, 0, 0.1, ++episode};
      f.env->reset(spec);
      obstacles += f.env->disturbances();
      ++resets;
      t = 0;
      state.ResumeTiming();
    }
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["obstacles_per_episode"] = resets ? static_cast<double>(obstacles) / resets : 0.0;
}
BENCHMARK(BM_VpamEnvStep);

// The same 9 casts an env step makes (8 rays of the local view, 1 sweep of the motion), straight through
// b2World::RayCast on a world with the same walls and 4 obstacles, with a closest-hit callback.
class Closest : public b2RayCastCallback {
 public:
  float ReportFixture(b2Fixture*, const b2Vec2&, const b2Vec2&, float fraction) override {
    best = std::min(best, fraction);
    return fraction;
  }
  float best = 1.0f;
};

void BM_RawBox2dNineRayCasts(benchmark::State& state) {
  Fixture& f = Fixture::get();
  b2World world(b2Vec2(0, 0));
  b2BodyDef def;
  b2Body* body = world.CreateBody(&def);
  for (const Segment& s :
       f.env->observation_space().dim() ? maps_from_json(f.dataset.worlds, "perf")->at(0) : std::vector<Segment>{}) {
    b2EdgeShape e;
    e.SetTwoSided(b2Vec2(static_cast<float>(s.x0), static_cast<float>(s.y0)),
                  b2Vec2(static_cast<float>(s.x1), static_cast<float>(s.y1)));
    body->CreateFixture(&e, 0);
  }
  for (int k = 0; k < 4; ++k) {
    b2PolygonShape box;
    box.SetAsBox(0.6f, 0.675f, b2Vec2(-5.0f + 3 * k, 3.0f), 0);
    body->CreateFixture(&box, 0);
  }
  const auto seen = f.dataset.split("seen");
  Rng rng(2);
  size_t i = 0;
  const float L = 5.0f, D = 5.0f;
  static constexpr float kDirs[8][2] = {{0, 1}, {0, -1}, {-1, 0}, {1, 0}, {-1, 1}, {1, 1}, {-1, -1}, {1, -1}};
  for (auto _ : state) {
    const Demo* d = seen[i % seen.size()];
    const int t = static_cast<int>(i % static_cast<size_t>(d->length));
    ++i;
    const b2Vec2 p(static_cast<float>(d->sim_states[2 * t] + rng.uniform(-0.1, 0.1)),
                   static_cast<float>(d->sim_states[2 * t + 1] + rng.uniform(-0.1, 0.1)));
    float sum = 0;
    for (const auto& dir : kDirs) {
      Closest cb;
      const float len = (dir[0] != 0 && dir[1] != 0) ? D : L;
      world.RayCast(&cb, p, p + b2Vec2(dir[0] * len, dir[1] * len));
      sum += cb.best;
    }
    Closest sweep;
    world.RayCast(&sweep, p, p + b2Vec2(d->actions[2 * t], d->actions[2 * t + 1]));
    sum += sweep.best;
    benchmark::DoNotOptimize(sum);
  }
  state.counters["casts_per_s"] =
      benchmark::Counter(9.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RawBox2dNineRayCasts);

void BM_VpamReset(benchmark::State& state) {
  Fixture& f = Fixture::get();
  const auto seen = f.dataset.split("seen");
  uint64_t k = 0;
  int obstacles = 0;
  for (auto _ : state) {
    EpisodeSpec spec{seen[k % seen.size()], 0, 0.1, k};
    ++k;
    benchmark::DoNotOptimize(f.env->reset(spec));
    obstacles += f.env->disturbances();
  }
  state.counters["obstacles_per_reset"] = static_cast<double>(obstacles) / static_cast<double>(k);
}
BENCHMARK(BM_VpamReset);

// The same reset after N earlier resets of a fresh env (a soak): a long run must cost per reset what a short one does.
void BM_VpamResetAfter(benchmark::State& state) {
  Fixture& f = Fixture::get();
  const auto seen = f.dataset.split("seen");
  auto env = std::make_unique<VpamEnv>(f.config, maps_from_json(f.dataset.worlds, "perf"));
  uint64_t k = 0;
  for (int64_t i = 0; i < state.range(0); ++i, ++k) env->reset(EpisodeSpec{seen[k % seen.size()], 0, 0.1, k});
  for (auto _ : state) {
    EpisodeSpec spec{seen[k % seen.size()], 0, 0.1, k};
    ++k;
    benchmark::DoNotOptimize(env->reset(spec));
  }
}
BENCHMARK(BM_VpamResetAfter)->Arg(0)->Arg(200000)->Iterations(20000);

void BM_DatasetSingleMap(benchmark::State& state) {
  const VpamConfig c = parse_setting("single-map/no-obstacles/coords");
  size_t demos = 0;
  for (auto _ : state) demos = vpam::generate_dataset(c, 0, "full").demos.size();
  state.counters["demos"] = static_cast<double>(demos);
}
BENCHMARK(BM_DatasetSingleMap)->Unit(benchmark::kMillisecond);

void BM_DatasetMultiMap(benchmark::State& state) {
  const VpamConfig c = parse_setting("multi-map/no-obstacles/coords");
  size_t demos = 0;
  for (auto _ : state) demos = vpam::generate_dataset(c, 0, "full").demos.size();
  state.counters["demos"] = static_cast<double>(demos);
}
BENCHMARK(BM_DatasetMultiMap)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
