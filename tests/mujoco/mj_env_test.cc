// SPDX-License-Identifier: MIT
// The MuJoCo env and tasks: sizes, experts' success rates, disturbances, bit-exact save/restore and demo replay.
#include "suites/mujoco/mj_env.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "suites/core/error.h"
#include "suites/mujoco/mj_suite.h"
#include "suites/mujoco/mj_tasks.h"

namespace osil::mujoco {
namespace {

std::vector<std::string> all_tasks() {
  std::vector<std::string> t = gym_task_names();
  for (const std::string& n : metaworld_task_names()) t.push_back(n);
  for (const std::string& n : manipulation_task_names()) t.push_back(n);
  return t;
}

struct EpisodeOutcome {
  bool success = false;
  int steps = 0;
  int disturbances = 0;
  std::vector<float> gripper_commands;  // applied action[3] per step (Meta-World-like tasks)
  std::vector<double> object_z;         // obs[6] after each step (Meta-World-like tasks)
};

// Runs the task's expert on one random variant.
EpisodeOutcome run_expert(MjEnv& env, uint64_t seed, bool disturb) {
  const MjTask& task = env.task();
  Rng rng(derive_seed(seed, "test/variant"));
  const std::vector<double> params = task.sample_variant(rng);
  auto expert = task.make_expert();
  expert->reset(params);
  env.reset_variant(params, seed, disturb);
  std::vector<float> a(task.def().act_space.dim());
  EpisodeOutcome out;
  while (true) {
    expert->act(env.model(), env.mutable_data(), a.data());
    const StepResult& r = env.step(a.data());
    ++out.steps;
    if (a.size() == 4) {
      out.gripper_commands.push_back(env.applied_action()[3]);
      out.object_z.push_back(r.obs[6]);
    }
    if (r.terminated || r.truncated) {
      out.success = r.info.success;
      out.disturbances = r.info.disturbances;
      return out;
    }
  }
}

TEST(MjEnv, TasksHaveTheDocumentedSizes) {
  const struct {
    const char* task;
    size_t obs, act;
    int horizon, nu;
  } want[] = {{"reacher", 10, 2, 50, 2},          {"pusher", 23, 7, 100, 7},          {"shelf-place", 39, 4, 150, 2},
              {"peg-insert-side", 39, 4, 150, 2}, {"pick-place-hole", 39, 4, 150, 2}, {"sweep", 39, 4, 150, 2},
              {"grasp", 17, 4, 100, 2},           {"stack", 17, 4, 250, 2},           {"collect", 17, 4, 300, 2}};
  for (const auto& w : want) {
    const auto task = make_task(w.task);
    MjEnv env(task, false);
    EXPECT_EQ(env.observation_space().dim(), w.obs) << w.task;
    EXPECT_EQ(env.observation_space().names.size(), w.obs) << w.task;
    EXPECT_EQ(env.action_space().dim(), w.act) << w.task;
    EXPECT_EQ(env.horizon(), w.horizon) << w.task;
    EXPECT_EQ(env.model().nu, w.nu) << w.task;
    EXPECT_EQ(env.full_state_dim(),
              static_cast<size_t>(1 + env.model().nq + 2 * env.model().nv + env.model().na + 7 * env.model().nmocap));
  }
  // Meta-World's horizon is an option; the goal block of the observation is zeroed.
  TaskOptions long_horizon;
  long_horizon.horizon = 500;
  EXPECT_EQ(make_task("sweep", long_horizon)->def().horizon, 500);
  MjEnv env(make_task("shelf-place"), false);
  Rng rng(3);
  const float* obs = env.reset_variant(env.task().sample_variant(rng), 3, false);
  EXPECT_EQ(obs[36], 0.0f);
  EXPECT_EQ(obs[37], 0.0f);
  EXPECT_EQ(obs[38], 0.0f);
  // The previous-frame block starts as a copy of the first frame.
  for (int i = 0; i < 18; ++i) EXPECT_EQ(obs[18 + i], obs[i]) << i;
}

TEST(MjEnv, ExpertsSucceedOnRandomVariants) {
  // At least 95 of 100 random variants of each task's own start distribution: below that, the generator's dropping
  // of failures would leave part of the distribution out of the splits.
  for (const std::string& name : all_tasks()) {
    MjEnv env(make_task(name), false);
    int ok = 0;
    for (int i = 0; i < 100; ++i) ok += run_expert(env, static_cast<uint64_t>(i), false).success;
    EXPECT_GE(ok, 95) << name;
  }
}

TEST(MjSuite, ExpertReportCountsPerRegion) {
  const auto gym = SuiteRegistry::instance().create("gymnasium");
  const json r = gym->expert_report("pusher/disturbance", 40, 0);
  int variants = 0, success = 0;
  for (const auto& [region, v] : r["regions"].items()) {
    EXPECT_EQ(region.size(), 4u) << region;  // x<i>y<j>
    variants += v["variants"].get<int>();
    success += v["success"].get<int>();
    EXPECT_LE(v["success_disturbed"].get<int>(), v["variants"].get<int>());
  }
  EXPECT_EQ(variants, 40);
  EXPECT_EQ(r["overall"]["success"].get<int>(), success);
  EXPECT_GE(r["regions"].size(), 5u);  // the start box's 3 x 3 grid, less the cells the 0.17 m exclusion empties
  EXPECT_FALSE(gym->expert_report("reacher/no-disturbance", 3, 0)["overall"].contains("success_disturbed"));
  EXPECT_THROW(SuiteRegistry::instance().create("vpam")->expert_report("single-map/obstacles/coords", 3, 0),
               InputError);
}

TEST(MjEnv, PegInsertSideSucceedsOnlyWithThePegInTheHole) {
  MjEnv env(make_task("peg-insert-side"), false);
  const mjModel& m = env.model();
  const int head = mj_name2id(&m, mjOBJ_SITE, "peg_head"), entrance = mj_name2id(&m, mjOBJ_SITE, "hole_entrance");
  ASSERT_GE(head, 0);
  ASSERT_GE(entrance, 0);
  for (uint64_t seed = 0; seed < 10; ++seed) {
    Rng rng(derive_seed(seed, "test/variant"));
    const std::vector<double> params = env.task().sample_variant(rng);
    auto expert = env.task().make_expert();
    expert->reset(params);
    env.reset_variant(params, seed, false);
    std::vector<float> a(4);
    bool success = false;
    for (int t = 0; t < env.horizon() && !success; ++t) {
      expert->act(env.model(), env.mutable_data(), a.data());
      success = env.step(a.data()).info.success;
    }
    ASSERT_TRUE(success) << "seed " << seed;
    // At success the head is at most 4 mm outside the entrance face (Meta-World's geometry) and inside its section.
    const double* h = env.data().site_xpos + 3 * head;
    const double* e = env.data().site_xpos + 3 * entrance;
    EXPECT_LT(h[0], e[0] + 0.0045) << "seed " << seed;
    EXPECT_LT(std::abs(h[1] - e[1]), 0.03) << "seed " << seed;
    EXPECT_LT(std::abs(h[2] - e[2]), 0.03) << "seed " << seed;
  }
  // The peg lined up 3 cm in front of the entrance, as the expert holds it before sliding in, is no success.
  Rng rng(3);
  env.reset_variant(env.task().sample_variant(rng), 3, false);
  mjData& d = env.mutable_data();
  const int peg_qpos = m.jnt_qposadr[mj_name2id(&m, mjOBJ_JOINT, "object")];
  const double* e = d.site_xpos + 3 * entrance;
  const double placed[3] = {e[0] + 0.03 + 0.07, e[1], e[2]};  // the head is 0.07 m from the peg's centre along -x
  for (int i = 0; i < 3; ++i) d.qpos[peg_qpos + i] = placed[i];
  mj_kinematics(&m, &d);
  EXPECT_FALSE(env.task().success(m, d));
  d.qpos[peg_qpos] -= 0.03;  // head at the entrance
  mj_kinematics(&m, &d);
  EXPECT_TRUE(env.task().success(m, d));
}

TEST(MjEnv, SweepIsMetaWorldsCarryToAGoalOnTheObjectsLine) {
  MjEnv env(make_task("sweep"), false);
  const mjModel& m = env.model();
  const int object = mj_name2id(&m, mjOBJ_BODY, "object"), goal = mj_name2id(&m, mjOBJ_BODY, "goal");
  for (uint64_t seed = 0; seed < 5; ++seed) {
    Rng rng(seed);
    const std::vector<double> params = env.task().sample_variant(rng);
    ASSERT_EQ(params.size(), 2u);
    env.reset_variant(params, seed, false);
    const double* g = env.data().mocap_pos + 3 * m.body_mocapid[goal];
    EXPECT_EQ(g[0], 0.5);
    EXPECT_EQ(g[1], env.data().xpos[3 * object + 1]);  // Meta-World v2: _target_pos[1] = obj_pos[1]
    // The expert grasps the cube and carries it: it leaves the table on the way.
    const EpisodeOutcome e = run_expert(env, seed, false);
    EXPECT_TRUE(e.success);
    EXPECT_GT(*std::max_element(e.object_z.begin(), e.object_z.end()), 0.02 + 0.01) << "seed " << seed;
  }
  // The push style keeps a puck on slides and an expert that never lifts it.
  TaskOptions push_style;
  push_style.sweep_style = "push";
  MjEnv push(make_task("sweep", push_style), false);
  const EpisodeOutcome e = run_expert(push, 1, false);
  EXPECT_TRUE(e.success);
  EXPECT_LT(*std::max_element(e.object_z.begin(), e.object_z.end()), 0.011);
  EXPECT_EQ(push.task().expert_name(), "mw-phases-sweep-push");
}

TEST(MjEnv, PusherObservesBodyOriginsAsGymnasium) {
  MjEnv env(make_task("pusher"), false);
  Rng rng(2);
  const float* obs = env.reset_variant(env.task().sample_variant(rng), 2, false);
  const mjModel& m = env.model();
  const int tips = mj_name2id(&m, mjOBJ_BODY, "tips_arm");
  // get_body_com is data.body(name).xpos: the body origin, 0.1 m from tips_arm's centre of mass.
  for (int c = 0; c < 3; ++c) EXPECT_EQ(obs[14 + c], static_cast<float>(env.data().xpos[3 * tips + c])) << c;
  const double* com = env.data().xipos + 3 * tips;
  EXPECT_NEAR(std::hypot(obs[14] - com[0], obs[15] - com[1], obs[16] - com[2]), 0.1, 1e-6);
}

TEST(MjEnv, MetaWorldQuaternionOrderIsPerTask) {
  // Meta-World v2 writes scipy's (x, y, z, w) for shelf-place and peg-insert-side, MuJoCo's (w, x, y, z) otherwise;
  // an object at rest is unrotated, so its w of 1 sits at [10] or at [7].
  for (const auto& [name, w_index] : std::vector<std::pair<std::string, int>>{
           {"shelf-place", 10}, {"peg-insert-side", 10}, {"pick-place-hole", 7}, {"sweep", 7}}) {
    MjEnv env(make_task(name), false);
    Rng rng(1);
    const float* obs = env.reset_variant(env.task().sample_variant(rng), 1, false);
    EXPECT_NEAR(obs[w_index], 1.0f, 1e-6) << name;
    EXPECT_NE(env.observation_space().names[w_index].find("quat w"), std::string::npos) << name;
  }
}

TEST(MjEnv, DropDisturbanceFiresOnceAfterTheLiftAndOnlyWhenOn) {
  const struct {
    const char* name;
    double rest_z;  // [m] the object's nominal rest height, from which the lift is measured
    double lift;    // [m] the authors' triggers: 1 mm (shelf, hole), 5 mm (peg)
  } tasks[] = {{"shelf-place", 0.02, 0.001}, {"peg-insert-side", 0.015, 0.005}, {"pick-place-hole", 0.02, 0.001}};
  for (const auto& [name, rest, lift] : tasks) {
    MjEnv env(make_task(name), /*disturb=*/true);
    for (uint64_t seed = 0; seed < 5; ++seed) {
      const EpisodeOutcome off = run_expert(env, seed, /*disturb=*/false);
      EXPECT_EQ(off.disturbances, 0) << name;
      const EpisodeOutcome on = run_expert(env, seed, /*disturb=*/true);
      ASSERT_EQ(on.disturbances, 1) << name << " seed " << seed;
      // Before the object rose `lift` the expert's gripper command is untouched; then it is forced open (-1).
      size_t lifted = 0;
      while (lifted < on.object_z.size() && on.object_z[lifted] <= rest + lift) ++lifted;
      ASSERT_LT(lifted + 1, on.gripper_commands.size());
      for (size_t t = 0; t <= lifted; ++t)
        EXPECT_EQ(on.gripper_commands[t], off.gripper_commands[t]) << name << " t " << t;
      EXPECT_EQ(on.gripper_commands[lifted + 1], -1.0f) << name;
    }
  }
  // A no-disturbance setting never disturbs, whatever the episode asks for.
  MjEnv quiet(make_task("shelf-place"), /*disturb=*/false);
  EXPECT_EQ(run_expert(quiet, 1, true).disturbances, 0);
}

TEST(MjEnv, RandomActionAndArmPushDisturbances) {
  MjEnv sweep(make_task("sweep"), true);
  const EpisodeOutcome e = run_expert(sweep, 7, true);
  // Probability 0.5 per step: the count is Binomial(steps, 0.5).
  EXPECT_GT(e.disturbances, e.steps / 4);
  EXPECT_LT(e.disturbances, 3 * e.steps / 4);
  EXPECT_EQ(run_expert(sweep, 7, false).disturbances, 0);
  TaskOptions cap;
  cap.random_action_max = 5;
  MjEnv capped(make_task("sweep", cap), true);  // an optional cap (neither the paper's nor the authors')
  EXPECT_EQ(run_expert(capped, 7, true).disturbances, 5);
  // The authors' code replaces the action with probability 0.6; the option's count follows it.
  TaskOptions authors_p;
  authors_p.random_action_p = 0.6;
  MjEnv authors(make_task("sweep", authors_p), true);
  int replaced = 0, steps = 0;
  for (uint64_t seed = 0; seed < 4; ++seed) {
    const EpisodeOutcome o = run_expert(authors, seed, true);
    replaced += o.disturbances, steps += o.steps;
  }
  EXPECT_NEAR(static_cast<double>(replaced) / steps, 0.6, 0.06);
  for (const char* name : {"reacher", "pusher"}) {
    MjEnv env(make_task(name), true);
    EXPECT_EQ(run_expert(env, 2, true).disturbances, 1) << name;  // one push per episode
    EXPECT_EQ(run_expert(env, 2, false).disturbances, 0) << name;
  }
}

TEST(MjEnv, SaveRestoreReproducesTheTrajectoryBitForBit) {
  for (const std::string& name : all_tasks()) {
    MjEnv env(make_task(name), true);
    Rng rng(11);
    const std::vector<double> params = env.task().sample_variant(rng);
    auto expert = env.task().make_expert();
    env.reset_variant(params, 11, true);
    std::vector<float> a(env.action_space().dim());
    for (int t = 0; t < 20; ++t) {
      expert->act(env.model(), env.mutable_data(), a.data());
      env.step(a.data());
    }
    const MjEnv::Snapshot snap = env.save();
    std::vector<std::vector<float>> actions, first, second;
    for (int t = 0; t < 25; ++t) {
      expert->act(env.model(), env.mutable_data(), a.data());
      actions.push_back(a);
      const StepResult& r = env.step(a.data());
      first.emplace_back(r.obs, r.obs + env.observation_space().dim());
    }
    env.restore(snap);
    for (const auto& act : actions) {
      const StepResult& r = env.step(act.data());
      second.emplace_back(r.obs, r.obs + env.observation_space().dim());
    }
    for (size_t t = 0; t < first.size(); ++t)
      ASSERT_EQ(std::memcmp(first[t].data(), second[t].data(), first[t].size() * sizeof(float)), 0)
          << name << " diverged at step " << t << " after restore";
  }
}

TEST(MjEnv, DemoFullStatesReplayTheDemoExactly) {
  // Starting at any demo step from its stored state and replaying the demo's actions reproduces its observations.
  for (const std::string& name : all_tasks()) {
    MjEnv env(make_task(name), false);
    Demo demo;
    bool recorded = false;
    for (uint64_t seed = 5; seed < 15 && !recorded; ++seed) {
      Rng rng(seed);
      recorded = record_expert_demo(env, env.task().sample_variant(rng), seed, demo);
    }
    ASSERT_TRUE(recorded) << name;
    const size_t od = env.observation_space().dim(), ad = env.action_space().dim();
    for (int k : {0, demo.length / 2}) {
      EpisodeSpec spec;
      spec.demo = &demo;
      spec.start_step = k;
      spec.start_noise = 0;
      spec.seed = 1;
      const float* obs = env.reset(spec);
      // The first frame block is exact; at k > 0 the previous-frame block restarts as a copy (documented).
      ASSERT_EQ(std::memcmp(obs, demo.state(k, od), (od == 39 ? 18 : od) * sizeof(float)), 0) << name << " k " << k;
      for (int t = k; t + 1 < demo.length; ++t) {
        const StepResult& r = env.step(demo.action(t, ad));
        ASSERT_EQ(std::memcmp(r.obs, demo.state(t + 1, od), od * sizeof(float)), 0) << name << " step " << t;
      }
    }
  }
}

TEST(MjEnv, StartNoisePerturbsOnlyTheRobot) {
  MjEnv env(make_task("reacher"), false);
  Demo demo;
  Rng rng(9);
  ASSERT_TRUE(record_expert_demo(env, env.task().sample_variant(rng), 9, demo));
  EpisodeSpec spec;
  spec.demo = &demo;
  spec.seed = 4;  // start_noise < 0: the task's 0.1 rad
  const float* obs = env.reset(spec);
  EXPECT_NE(obs[0], demo.states[0]);  // cos joint0 moved
  EXPECT_EQ(obs[4], demo.states[4]);  // target x stays
  EXPECT_EQ(obs[5], demo.states[5]);  // target y stays
  EXPECT_LE(std::abs(env.data().qpos[0] - demo.full_states[1]), 0.1 + 1e-12);
  // Pusher: Gymnasium's reset draws only the arm's joint velocities (U(+-0.005) rad/s); the angles stay the demo's.
  MjEnv pusher(make_task("pusher"), false);
  Demo push_demo;
  Rng push_rng(9);
  ASSERT_TRUE(record_expert_demo(pusher, pusher.task().sample_variant(push_rng), 9, push_demo));
  spec.demo = &push_demo;
  const float* p = pusher.reset(spec);
  for (int j = 0; j < 7; ++j) {
    EXPECT_EQ(p[j], push_demo.states[j]) << j;  // angles exact
    EXPECT_LE(std::abs(pusher.data().qvel[j]), 0.005) << j;
  }
  EXPECT_NE(p[7], push_demo.states[7]);
}

TEST(MjEnv, NonFiniteActionsDoNotPoisonTheSimulator) {
  MjEnv env(make_task("pusher"), false);
  Rng rng(1);
  env.reset_variant(env.task().sample_variant(rng), 1, false);
  std::vector<float> a(7, std::numeric_limits<float>::quiet_NaN());
  const StepResult& r = env.step(a.data());
  for (size_t i = 0; i < 23; ++i) EXPECT_TRUE(std::isfinite(r.obs[i])) << i;
}

// A force no actuator can give (1e15 N and N m on the body of the first joint) makes qacc huge: MuJoCo warns and resets
// mjData. The env must end the episode there as an unstable failure, not step on from the model's default pose, and
// MuJoCo's warning must not land in a MUJOCO_LOG.TXT in the working folder.
TEST(MjEnv, ASimulatorBlowUpEndsTheEpisodeAsAnUnstableFailure) {
  const bool log_before = std::filesystem::exists("MUJOCO_LOG.TXT");
  for (const char* name : {"reacher", "shelf-place", "grasp"}) {
    SCOPED_TRACE(name);
    MjEnv env(make_task(name), false);
    Rng rng(3);
    const std::vector<double> params = env.task().sample_variant(rng);
    std::vector<float> a(env.action_space().dim(), 0.0f);
    env.reset_variant(params, 3, false);
    for (int t = 0; t < 3; ++t) {
      const StepResult& r = env.step(a.data());
      ASSERT_FALSE(r.info.unstable);
      ASSERT_FALSE(r.terminated);
    }
    const int body = env.model().jnt_bodyid[0];                        // a body that can move
    std::fill_n(env.mutable_data().xfrc_applied + 6 * body, 6, 1e15);  // force and torque on every axis
    const StepResult& r = env.step(a.data());
    EXPECT_TRUE(r.info.unstable);
    EXPECT_TRUE(r.info.failure);
    EXPECT_FALSE(r.info.success);
    EXPECT_TRUE(r.terminated);
    EXPECT_FALSE(r.truncated);
    EXPECT_EQ(r.reward, -1.0);
    // The next episode starts clean.
    env.reset_variant(params, 4, false);
    EXPECT_FALSE(env.step(a.data()).info.unstable);
  }
  if (!log_before) {
    EXPECT_FALSE(std::filesystem::exists("MUJOCO_LOG.TXT"));
  }
}

TEST(MjSuite, GoldenDatasetChecksums) {
  // Smoke datasets (12 expert demos each, seed 0): any change to models, experts, physics settings or the RNG
  // shows up here. Regenerate deliberately and say why in the commit.
  const struct {
    const char* suite;
    const char* setting;
    const char* checksum;
  } golden[] = {{"gymnasium", "reacher/no-disturbance", "16be53127ed23900"},
                {"gymnasium", "pusher/no-disturbance", "6eacf3ca288f7464"},
                {"metaworld", "shelf-place/no-disturbance", "6fb9bea1da234148"},
                {"metaworld", "peg-insert-side/no-disturbance", "f40ff58e0e9872d1"},
                {"metaworld", "pick-place-hole/no-disturbance", "2caa9cd02b7b3686"},
                {"metaworld", "sweep/no-disturbance", "683e09051c30bf87"},
                {"manipulation", "grasp", "2e7a3bff2a7aa6c3"},
                {"manipulation", "stack", "8ba5419a7570d433"},
                {"manipulation", "collect", "47355fca174a8d66"}};
  for (const auto& g : golden) {
    const auto suite = SuiteRegistry::instance().create(g.suite);
    const Dataset a = suite->generate_dataset(g.setting, 0, "smoke");
    const json j = dataset_to_json(a);
    EXPECT_EQ(j["checksum"].get<std::string>(), g.checksum) << g.setting;
    // Same seed, same bytes; and the JSON form round-trips with its full states.
    EXPECT_EQ(dataset_to_json(suite->generate_dataset(g.setting, 0, "smoke")).dump(), j.dump()) << g.setting;
    const Dataset back = dataset_from_json(j, "test");
    ASSERT_EQ(back.demos.size(), a.demos.size());
    EXPECT_EQ(back.full_state_dim, a.full_state_dim);
    EXPECT_EQ(back.demos[3].full_states, a.demos[3].full_states);
    EXPECT_EQ(a.split("seen").size(), 6u);
    EXPECT_EQ(a.split("new_demo").size(), 6u);
    EXPECT_EQ(a.split("val_demo").size(), 4u);
    suite->validate_dataset(back, g.setting);
  }
}

TEST(MjSuite, PaperSizedSplits) {
  const auto suite = SuiteRegistry::instance().create("gymnasium");
  const Dataset d = suite->generate_dataset("reacher/no-disturbance", 0, "full");
  EXPECT_EQ(d.demos.size(), 360u);
  EXPECT_EQ(d.split("seen").size(), 60u);
  EXPECT_EQ(d.split("new_demo").size(), 240u);
  EXPECT_EQ(d.split("val_demo").size(), 60u);
  EXPECT_EQ(d.split("val_demo").front()->id, 300);  // appended: the paper's 300 demos keep their ids
  EXPECT_EQ(d.demos[0].length, 50);
}

TEST(MjSuite, BadSettingsAndDatasetsGiveClearErrors) {
  const auto mw = SuiteRegistry::instance().create("metaworld");
  const auto expect_error = [&](const std::string& setting, const std::string& fragment) {
    try {
      mw->setting_config(setting);
      ADD_FAILURE() << setting << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_error("shelf-place", "expected one of: shelf-place/no-disturbance");
  expect_error("reacher/no-disturbance", "unknown setting");  // a task of the other suite
  expect_error("sweep/sometimes", "unknown setting");
  expect_error("sweep/disturbance:horizon=0", "horizon=0 must be");
  expect_error("sweep/disturbance:speed=2", "unknown option 'speed'");
  expect_error("sweep/disturbance:horizon", "must be key=value");
  expect_error("sweep/disturbance:demos=10,seen=10", "must be below demos");
  expect_error("sweep/disturbance:style=fling", "not a sweep style");
  expect_error("shelf-place/disturbance:style=push", "applies to sweep only");
  expect_error("sweep/disturbance:random_action_p=1.5", "random_action_p");
  EXPECT_EQ(mw->setting_config("sweep/disturbance:random_action_p=0.6")["disturbance_definition"]["probability"], 0.6);
  EXPECT_EQ(mw->setting_config("sweep/no-disturbance:style=push")["model"], "mw_sweep_push");
  EXPECT_EQ(mw->setting_config("sweep/disturbance:horizon=500")["horizon"], 500);
  // A dataset of another task is refused, naming both.
  const Dataset d = mw->generate_dataset("sweep/no-disturbance", 0, "smoke");
  try {
    mw->validate_dataset(d, "shelf-place/no-disturbance");
    ADD_FAILURE() << "a sweep dataset passed for shelf-place";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'sweep'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_task("nosuchtask"), InputError);
}

}  // namespace
}  // namespace osil::mujoco
