// SPDX-License-Identifier: MIT
// The manipulation suite (grasp, stack, collect, multi-task): the state and action the paper describes, blockers
// that a straight approach hits, success and failure tests, and the multi-task dataset and env.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "suites/core/error.h"
#include "suites/core/suite.h"
#include "suites/mujoco/mj_suite.h"
#include "suites/mujoco/mj_tasks.h"

namespace osil::mujoco {
namespace {

constexpr double kActionScale = 0.02;  // [m per unit action], the suite's documented scale

// Puts object i's free joint at (x, y, z), upright, at rest; then recomputes positions and contacts.
void place(MjEnv& env, int i, double x, double y, double z) {
  const mjModel& m = env.model();
  mjData& d = env.mutable_data();
  const std::string name = "object" + std::to_string(i);
  const int adr = m.jnt_qposadr[mj_name2id(&m, mjOBJ_JOINT, name.c_str())];
  const double q[7] = {x, y, z, 1, 0, 0, 0};
  std::copy(q, q + 7, d.qpos + adr);
  mj_forward(&m, &d);
}

TEST(Manipulation, StateIsGripperObjectsAndFingersAndTheGripperOpensOnPositive) {
  MjEnv env(make_task("stack"), false);
  Rng rng(1);
  const std::vector<double> p = env.task().sample_variant(rng);
  const float* obs = env.reset_variant(p, 1, false);
  EXPECT_NEAR(obs[0], -0.30, 1e-6);  // the gripper starts above the desk's -x end
  EXPECT_NEAR(obs[2], 0.15, 1e-6);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(obs[3 + 3 * i], p[2 * i], 1e-6) << i;
    EXPECT_NEAR(obs[4 + 3 * i], p[2 * i + 1], 1e-6) << i;
    EXPECT_NEAR(obs[5 + 3 * i], 0.02, 1e-6) << i;  // resting on the desk
  }
  for (int i = 12; i < 15; ++i) EXPECT_EQ(obs[i], 0.0f) << "stack has three cubes; slot 3 stays zero";
  EXPECT_NEAR(obs[15], 0.05, 1e-6);  // fingers relative to the gripper, open
  EXPECT_NEAR(obs[16], -0.05, 1e-6);
  // dz = +1 raises the gripper by up to 2 cm a step; dc <= 0 closes the fingers, dc > 0 opens them.
  const float up_close[4] = {0, 0, 1, -1}, close[4] = {0, 0, 0, -1};
  for (int t = 0; t < 5; ++t) env.step(up_close);
  for (int t = 0; t < 5; ++t) env.step(close);
  const float* closed = env.step(close).obs;
  EXPECT_NEAR(closed[2], 0.15 + 5 * kActionScale, 0.005);
  EXPECT_LT(closed[15], 0.001);  // the pads meet
  EXPECT_GT(closed[16], -0.001);
  const float open[4] = {0, 0, 0, 0.01f};
  for (int t = 0; t < 10; ++t) env.step(open);
  EXPECT_NEAR(env.step(open).obs[15], 0.05, 1e-3);
}

// A policy that drives the gripper in a straight line from its start to the target's centre with the fingers open:
// what the blockers are placed to stop.
TEST(Manipulation, GraspBlockersStopTheStraightApproachButNotTheExpert) {
  const auto task = make_task("grasp");
  MjEnv env(task, false);
  int blocked = 0, expert_ok = 0;
  constexpr int kVariants = 40;
  for (int v = 0; v < kVariants; ++v) {
    Rng rng(derive_seed(7, "variant", static_cast<uint64_t>(v)));
    const std::vector<double> p = task->sample_variant(rng);
    const float* obs = env.reset_variant(p, static_cast<uint64_t>(v), false);
    const double target[3] = {obs[3], obs[4], obs[5]};
    bool failed = false;
    for (int t = 0; t < task->def().horizon && !failed; ++t) {
      const double* mocap = env.data().mocap_pos;
      double step[3], most = 1;
      for (int i = 0; i < 3; ++i)
        step[i] = (target[i] - mocap[i]) / kActionScale, most = std::max(most, std::abs(step[i]));
      const float a[4] = {static_cast<float>(step[0] / most), static_cast<float>(step[1] / most),
                          static_cast<float>(step[2] / most), 1};
      const StepResult& r = env.step(a);
      failed = r.info.failure;
      if (failed) {
        EXPECT_TRUE(r.terminated);
        EXPECT_EQ(r.reward, -1.0);
        EXPECT_FALSE(r.info.success);
      }
    }
    blocked += failed;
    expert_ok += run_expert_episode(env, p, static_cast<uint64_t>(v), false);
  }
  RecordProperty("blocked_of_40", blocked);
  EXPECT_GE(blocked, kVariants * 9 / 10) << "the straight approach should touch a blocker";
  EXPECT_GE(expert_ok, kVariants - 1);
}

TEST(Manipulation, AnObjectOffTheDeskFailsTheEpisode) {
  for (const std::string& name : manipulation_task_names()) {
    MjEnv env(make_task(name), false);
    Rng rng(2);
    env.reset_variant(env.task().sample_variant(rng), 2, false);
    place(env, 1, 0.45, 0.0, 0.02);  // beyond the desk's +x edge (0.35 m)
    const float hold[4] = {0, 0, 0, 1};
    bool failed = false;
    for (int t = 0; t < 20 && !failed; ++t) {
      const StepResult& r = env.step(hold);
      failed = r.info.failure;
      if (failed) {
        EXPECT_TRUE(r.terminated && r.reward == -1.0) << name;
      }
    }
    EXPECT_TRUE(failed) << name;
  }
}

TEST(Manipulation, StackSucceedsOnlyForThreeLevelsStandingFree) {
  MjEnv env(make_task("stack"), false);
  Rng rng(3);
  env.reset_variant(env.task().sample_variant(rng), 3, false);
  const MjTask& task = env.task();
  place(env, 2, 0.1, 0.05, 0.02);
  place(env, 0, 0.1, 0.05, 0.06);
  place(env, 1, 0.105, 0.045, 0.10);
  EXPECT_TRUE(task.success(env.model(), env.data()));  // any order of the three cubes counts
  place(env, 1, 0.13, 0.05, 0.10);                     // 3 cm off the cube below
  EXPECT_FALSE(task.success(env.model(), env.data()));
  place(env, 1, 0.1, 0.2, 0.02);  // two levels only
  EXPECT_FALSE(task.success(env.model(), env.data()));
  // Held by the fingers, the stack does not count: run the expert and check the step before it lets go.
  const std::vector<double> p = task.sample_variant(rng);
  auto expert = task.make_expert();
  expert->reset(p);
  env.reset_variant(p, 4, false);
  float a[4];
  bool success = false;
  float last_grip = 1;
  for (int t = 0; t < task.def().horizon && !success; ++t) {
    expert->act(env.model(), env.mutable_data(), a);
    success = env.step(a).info.success;
    if (success) {
      EXPECT_GT(a[3], 0) << "succeeded while still holding the top cube";
    }
    last_grip = a[3];
  }
  EXPECT_TRUE(success);
  EXPECT_GT(last_grip, 0);
}

TEST(Manipulation, CollectSucceedsWithEveryCubeInTheArea) {
  MjEnv env(make_task("collect"), false);
  Rng rng(5);
  const std::vector<double> p = env.task().sample_variant(rng);
  env.reset_variant(p, 5, false);
  const double ax = p[6], ay = p[7];                          // the area's centre
  EXPECT_FALSE(env.task().success(env.model(), env.data()));  // the generator starts every cube outside it
  place(env, 0, ax - 0.04, ay - 0.04, 0.02);
  place(env, 1, ax + 0.04, ay - 0.04, 0.02);
  place(env, 2, ax + 0.0, ay + 0.06, 0.02);
  EXPECT_TRUE(env.task().success(env.model(), env.data()));
  place(env, 2, ax + 0.0, ay + 0.09, 0.02);  // its centre 2 cm outside the 14 x 14 cm area
  EXPECT_FALSE(env.task().success(env.model(), env.data()));
  place(env, 2, ax, ay, 0.08);  // above the area, not on the desk
  EXPECT_FALSE(env.task().success(env.model(), env.data()));
}

TEST(Manipulation, MultiTaskHoldsTwentySeenDemosPerTaskAndRunsEachInItsTask) {
  const auto suite = SuiteRegistry::instance().create("manipulation");
  const MjSuite& mj = dynamic_cast<const MjSuite&>(*suite);
  const MjSetting s = mj.parse("multi-task");
  EXPECT_EQ(s.tasks, manipulation_task_names());
  EXPECT_EQ(s.demos, 100);  // the paper: 100 per task, 20 for training, 240 new demos for the test
  EXPECT_EQ(s.seen, 20);
  const Dataset d = suite->generate_dataset("multi-task", 0, "smoke");
  suite->validate_dataset(d, "multi-task");
  EXPECT_EQ(dataset_to_json(d)["checksum"], "97ab99ac685a77bd");  // golden: regenerate deliberately
  ASSERT_EQ(d.worlds.size(), 3u);
  int per_task_seen[3] = {0, 0, 0};
  for (const Demo* demo : d.split("seen")) ++per_task_seen[demo->variant.world];
  for (int n : per_task_seen) EXPECT_EQ(n, 6);  // smoke: 6 seen per task
  EXPECT_EQ(d.split("new_demo").size(), 18u);
  EXPECT_EQ(d.split("val_demo").size(), 12u);
  // Every task's state is padded to one stride; replaying a demo of each task in the multi-task env reproduces it.
  auto env = suite->make_env("multi-task", d);
  EXPECT_EQ(env->horizon(), 300);
  for (int world = 0; world < 3; ++world) {
    const Demo* demo = nullptr;
    for (const Demo& x : d.demos)
      if (x.variant.world == world && !demo) demo = &x;
    ASSERT_NE(demo, nullptr);
    EXPECT_EQ(demo->full_states.size(), static_cast<size_t>(demo->length) * d.full_state_dim);
    EpisodeSpec spec;
    spec.demo = demo;
    spec.start_noise = 0;
    env->reset(spec);
    bool success = false;
    for (int t = 0; t < demo->length && !success; ++t) success = env->step(demo->action(t, 4)).info.success;
    EXPECT_TRUE(success) << "task " << world;
  }
  Demo stray = d.demos[0];
  stray.variant.world = 5;
  EpisodeSpec spec;
  spec.demo = &stray;
  EXPECT_THROW(env->reset(spec), InputError);
  Dataset bad = d;
  bad.demos[1].variant.world = 3;
  EXPECT_THROW(suite->validate_dataset(bad, "multi-task"), InputError);
  // The multi-task demos are their own draws, not those of the single-task settings.
  const Dataset grasp = suite->generate_dataset("grasp", 0, "smoke");
  EXPECT_NE(grasp.demos[0].variant.params, d.demos[0].variant.params);
}

TEST(Manipulation, BadSettingsGiveClearErrors) {
  const auto suite = SuiteRegistry::instance().create("manipulation");
  for (const char* bad : {"grasp/disturbance", "stack/no-disturbance", "sweep", "multi-task:seen=100",
                          "collect:style=push", "grasp:horizon=0"})
    EXPECT_THROW(suite->setting_config(bad), InputError) << bad;
  EXPECT_EQ(suite->setting_config("grasp:horizon=80")["horizon"], 80);
  EXPECT_EQ(suite->setting_config("multi-task")["tasks"].size(), 3u);
  EXPECT_EQ(suite->domain(), "manipulation");
}

// The `shift=` option: the scene moved as a whole after the demo, the unforeseen change these tasks can be run with.
TEST(Manipulation, ShiftMovesEveryObjectByOneOffsetOnDisturbedEpisodesOnly) {
  const auto suite = SuiteRegistry::instance().create("manipulation");
  EXPECT_EQ(suite->setting_config("stack:shift=0.03")["disturbance_definition"]["name"], "objects_shifted");
  EXPECT_EQ(suite->setting_config("stack")["disturbance_definition"]["name"], "none");
  EXPECT_THROW(SuiteRegistry::instance().create("metaworld")->setting_config("sweep/disturbance:shift=0.1"),
               InputError);
  const Dataset d = suite->generate_dataset("stack", 0, "smoke");
  auto env = suite->make_env("stack:shift=0.03", d);
  const Demo& demo = d.demos[0];
  EpisodeSpec spec;
  spec.demo = &demo;
  spec.start_noise = 0;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    spec.seed = seed;
    spec.disturb = true;
    const float* obs = env->reset(spec);
    const double dx = obs[3] - demo.states[3], dy = obs[4] - demo.states[4];
    EXPECT_GT(std::hypot(dx, dy), 0.0) << seed;
    EXPECT_LE(std::max(std::abs(dx), std::abs(dy)), 0.03 + 1e-6) << seed;
    for (int i = 1; i < 3; ++i) {  // the same offset for every cube, heights unchanged
      EXPECT_NEAR(obs[3 + 3 * i] - demo.states[3 + 3 * i], dx, 1e-5) << seed;
      EXPECT_NEAR(obs[4 + 3 * i] - demo.states[4 + 3 * i], dy, 1e-5) << seed;
      EXPECT_NEAR(obs[5 + 3 * i], demo.states[5 + 3 * i], 1e-6) << seed;
    }
    EXPECT_EQ(env->disturbances(), 1);
    spec.disturb = false;
    obs = env->reset(spec);
    for (int i = 0; i < 17; ++i) EXPECT_EQ(obs[i], demo.states[i]) << "undisturbed: the demo's own start";
  }
}

}  // namespace
}  // namespace osil::mujoco
