// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include "benchmark/learner.h"
#include "benchmark/runner.h"
#include "suites/vpam/vpam_suite.h"

namespace osil {
namespace {

std::unique_ptr<Learner> make(const std::string& name, size_t obs_dim) {
  auto l = LearnerRegistry::instance().create(name);
  TaskSpaces s;
  s.observation.low.assign(obs_dim, 0.0f);
  s.observation.high.assign(obs_dim, 1.0f);
  s.action.low.assign(2, -1.0f);
  s.action.high.assign(2, 1.0f);
  l->setup(s);
  return l;
}

Demo toy_demo() {
  Demo d;
  d.length = 3;
  d.states = {0, 0, 1, 0, 2, 0};  // obs_dim 2
  d.actions = {1, 0, 0, 1, -1, 0};
  return d;
}

TEST(Replay, PlaysTheDemoActionsThenStops) {
  const Demo d = toy_demo();
  auto im = make("replay", 2)->imitator(d);
  im->reset();
  float obs[2] = {9, 9}, a[2];
  for (int t = 0; t < 3; ++t) {
    im->act(obs, a);
    EXPECT_EQ(a[0], d.actions[2 * t]);
    EXPECT_EQ(a[1], d.actions[2 * t + 1]);
  }
  im->act(obs, a);
  EXPECT_EQ(a[0], 0.0f);
  im->reset();
  im->act(obs, a);
  EXPECT_EQ(a[0], 1.0f);  // reset restarts the replay
}

TEST(Match, TakesTheActionOfTheNearestDemoState) {
  const Demo d = toy_demo();
  auto im = make("match", 2)->imitator(d);
  float a[2];
  const float near_second[2] = {1.2f, 0.3f};
  im->act(near_second, a);
  EXPECT_EQ(a[0], 0.0f);
  EXPECT_EQ(a[1], 1.0f);
  const float far_right[2] = {7.0f, 0.0f};
  im->act(far_right, a);
  EXPECT_EQ(a[0], -1.0f);
  const float tie[2] = {0.5f, 0.0f};  // equidistant from states 0 and 1: the earlier wins
  im->act(tie, a);
  EXPECT_EQ(a[0], 1.0f);
}

TEST(Baselines, ReplayAndMatchSolveTheNoiseFreeSingleMap) {
  // Without start noise or obstacles, replaying a demo and matching its states both reach every goal.
  vpam::VpamSuite suite;
  const std::string setting = "single-map/no-obstacles/coords";
  const Dataset d = suite.generate_dataset(setting, 0, "smoke");
  for (const char* name : {"replay", "match"}) {
    auto env = suite.make_env(setting, d);
    auto l = LearnerRegistry::instance().create(name);
    l->setup({env->observation_space(), env->action_space(), env->horizon()});
    int success = 0;
    float a[2];
    for (const Demo& demo : d.demos) {
      auto im = l->imitator(demo);
      const float* obs = env->reset({&demo, 0, 0.0, 0});
      im->reset();
      for (int t = 0; t < env->horizon(); ++t) {
        im->act(obs, a);
        const StepResult& r = env->step(a);
        obs = r.obs;
        if (r.terminated || r.truncated) {
          success += r.info.success;
          break;
        }
      }
    }
    EXPECT_EQ(success, static_cast<int>(d.demos.size())) << name;
  }
}

}  // namespace
}  // namespace osil
