// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "suites/core/error.h"
#include "suites/vpam/vpam_env.h"
#include "suites/vpam/vpam_suite.h"

namespace osil::vpam {
namespace {

// A corridor map: the border plus a wall at y = 2 from x = -12 to 12, so moving up from y = 0 hits after 2.
std::shared_ptr<const MapSet> corridor() {
  auto m = std::make_shared<MapSet>();
  m->push_back({{-12, -12, 12, -12}, {12, -12, 12, 12}, {12, 12, -12, 12}, {-12, 12, -12, -12}, {-12, 2, 12, 2}});
  return m;
}

Demo straight_demo(int length) {
  Demo d;
  d.length = length;
  for (int t = 0; t < length; ++t) {
    d.sim_states.push_back(t);
    d.sim_states.push_back(0);
    d.actions.push_back(1);
    d.actions.push_back(0);
  }
  d.variant.params = {static_cast<double>(length), 0.0};
  return d;
}

TEST(VpamEnv, DeathOnContactIsTerminalWithTheDeathReward) {
  VpamEnv env(parse_setting("single-map/no-obstacles/coords"), corridor());
  const Demo demo = straight_demo(5);
  env.reset({&demo, 0, 0.0, 0});
  const float up[2] = {0, 1};
  EXPECT_FALSE(env.step(up).terminated);
  const StepResult& r = env.step(up);  // reaches y = 2: touching the wall kills
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_TRUE(r.info.failure);
  EXPECT_FALSE(r.info.success);
  EXPECT_EQ(r.reward, -1.0);
  EXPECT_DOUBLE_EQ(env.y(), 2.0);  // stopped at the contact point
}

TEST(VpamEnv, ActionsAreClippedToUnitSteps) {
  VpamEnv env(parse_setting("single-map/no-obstacles/coords"), corridor());
  const Demo demo = straight_demo(8);
  env.reset({&demo, 0, 0.0, 0});
  const float big[2] = {5.0f, -0.25f};
  env.step(big);
  EXPECT_DOUBLE_EQ(env.x(), 1.0);
  EXPECT_DOUBLE_EQ(env.y(), -0.25);
  const float nan[2] = {NAN, 0};
  EXPECT_THROW(env.step(nan), std::runtime_error);
}

TEST(VpamEnv, SuccessWithinHalfAUnitAtTheEndOfAStep) {
  VpamEnv env(parse_setting("single-map/no-obstacles/coords"), corridor());
  const Demo demo = straight_demo(4);  // goal (4, 0)
  env.reset({&demo, 0, 0.0, 0});
  const float right[2] = {1, 0};
  for (int k = 0; k < 3; ++k) EXPECT_FALSE(env.step(right).terminated);
  const float small[2] = {0.5f, 0.0f};  // ends at 3.5: exactly on the success radius
  const StepResult& r = env.step(small);
  EXPECT_TRUE(r.terminated);
  EXPECT_TRUE(r.info.success);
  EXPECT_EQ(r.reward, 1.0);
}

TEST(VpamEnv, TruncatesAtTheHorizonWithoutTermination) {
  VpamEnv env(parse_setting("single-map/no-obstacles/coords:horizon=50"), corridor());
  const Demo demo = straight_demo(4);
  env.reset({&demo, 0, 0.0, 0});
  const float still[2] = {0, 0};
  for (int t = 1; t < 50; ++t) ASSERT_FALSE(env.step(still).truncated);
  const StepResult& r = env.step(still);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(env.horizon(), 50);
}

TEST(VpamEnv, StartNoiseIsUniformWithinItsHalfWidth) {
  VpamEnv env(parse_setting("single-map/no-obstacles/coords"), corridor());
  const Demo demo = straight_demo(6);
  double lo = 1, hi = -1;
  for (uint64_t s = 0; s < 2000; ++s) {
    env.reset({&demo, 2, 0.1, s});
    EXPECT_LE(std::abs(env.x() - 2.0), 0.1);
    EXPECT_LE(std::abs(env.y()), 0.1);
    lo = std::min(lo, env.x() - 2.0);
    hi = std::max(hi, env.x() - 2.0);
  }
  EXPECT_LT(lo, -0.095);
  EXPECT_GT(hi, 0.095);
}

TEST(VpamEnv, ObservationLayoutFollowsTheSetting) {
  const auto maps = corridor();
  VpamEnv with(parse_setting("single-map/obstacles/coords"), maps);
  VpamEnv without(parse_setting("single-map/obstacles/no-coords"), maps);
  EXPECT_EQ(with.observation_space().dim(), 10u);
  EXPECT_EQ(without.observation_space().dim(), 8u);
  const Demo demo = straight_demo(4);
  const float* o = with.reset({&demo, 1, 0.0, 0});
  EXPECT_FLOAT_EQ(o[0], 2.0f);  // up: the wall at y = 2
  EXPECT_FLOAT_EQ(o[8], 1.0f);  // x
  EXPECT_FLOAT_EQ(o[9], 0.0f);  // y
  EXPECT_EQ(parse_setting("single-map/no-obstacles/coords").ray_length, 1.5);
  EXPECT_EQ(parse_setting("multi-map/no-obstacles/coords").ray_length, 5.0);
}

TEST(VpamSettings, BadSettingsNameWhatIsWrong) {
  try {
    parse_setting("single-map/rocks/coords");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("single-map/obstacles/coords"), std::string::npos);  // lists the names
  }
  EXPECT_THROW(parse_setting("single-map/obstacles/coords:horizon=0"), InputError);
  EXPECT_THROW(parse_setting("single-map/obstacles/coords:horizon=abc"), InputError);
  EXPECT_THROW(parse_setting("single-map/obstacles/coords:colour=red"), InputError);
  EXPECT_THROW(parse_setting("single-map/obstacles/coords:maze=kruskal"), InputError);
  EXPECT_EQ(parse_setting("single-map/obstacles/coords:horizon=50,maze=prim").horizon, 50);
}

// Golden hash of one full episode (obstacles on, the match imitator's rule inlined): any change to the maze,
// expert, obstacles, physics or rays changes it. Update deliberately, with a note in docs/fidelity.md.
TEST(VpamEnv, GoldenEpisodeHash) {
  const VpamConfig c = parse_setting("multi-map/obstacles/coords");
  const Dataset d = generate_dataset(c, 0, "smoke");
  VpamEnv env(c, maps_from_json(d.worlds, "test"));
  uint64_t h = 0xCBF29CE484222325ull;
  const auto mix = [&](const void* p, size_t n) { h = fnv1a64(std::string_view(static_cast<const char*>(p), n), h); };
  int obstacles = 0;
  for (int k = 0; k < 10; ++k) {
    const Demo& demo = d.demos[static_cast<size_t>(k)];
    const float* obs = env.reset({&demo, 0, 0.1, derive_seed(9, "golden", k)});
    obstacles += env.disturbances();
    for (int t = 0; t < 100; ++t) {
      // Nearest demo state's action.
      int best = 0;
      float bd = 1e30f;
      for (int s = 0; s < demo.length; ++s) {
        float dd = 0;
        for (size_t q = 0; q < d.obs_dim; ++q)
          dd += (demo.state(s, d.obs_dim)[q] - obs[q]) * (demo.state(s, d.obs_dim)[q] - obs[q]);
        if (dd < bd) bd = dd, best = s;
      }
      const StepResult& r = env.step(demo.action(best, 2));
      mix(r.obs, d.obs_dim * sizeof(float));
      const double pos[2] = {env.x(), env.y()};
      mix(pos, sizeof pos);
      obs = r.obs;
      if (r.terminated || r.truncated) break;
    }
  }
  EXPECT_GT(obstacles, 0);
  EXPECT_EQ(h, 0x9ea91aaf7634936eull) << std::hex << h;
}

}  // namespace
}  // namespace osil::vpam
