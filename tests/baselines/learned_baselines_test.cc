// SPDX-License-Identifier: MIT
// The paper's learned baselines (dcrl, cbmrl, trans4osil) on the trainer kit.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "baselines/trans4osil/trans4osil.h"
#include "ddt/ddt_learner.h"
#include "suites/core/error.h"
#include "tests/ddt/learner_checks.h"
#include "suites/core/io.h"
#include "suites/vpam/vpam_suite.h"

namespace osil::baselines {
namespace {

namespace fs = std::filesystem;

std::string tmp(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("osil-learned-baselines-" + name);
  fs::remove_all(p);
  return p.string();
}

struct Fixture {
  vpam::VpamSuite suite;
  std::string setting = "single-map/no-obstacles/coords";
  Dataset data = suite.generate_dataset(setting, 0, "smoke");
  TrainContext ctx(const std::string& ckpt = "") {
    TrainContext c;
    c.setting = setting;
    c.val_demo = data.split("val_demo");
    const auto seen = data.split("seen");
    c.seen.assign(seen.begin(), seen.begin() + std::min<size_t>(seen.size(), 4));
    c.make_env = [this] { return suite.make_env(setting, data); };
    c.seed = 3;
    c.checkpoint_dir = ckpt;
    return c;
  }
  /// A registered learner at the smoke budget, shrunk to seconds.
  std::unique_ptr<Learner> learner(const std::string& name,
                                   std::vector<std::pair<std::string, std::string>> extra = {}) {
    auto l = LearnerRegistry::instance().create(name);
    l->set_budget(parse_budget("smoke"));
    std::vector<std::pair<std::string, std::string>> options = {
        {"env_steps", "400"}, {"d_model", "16"}, {"ff", "32"}, {"batch", "32"}, {"demos_per_batch", "2"}};
    if (name != "trans4osil") options.insert(options.end(), {{"warmup_steps", "50"}, {"num_envs", "2"}});
    if (name != "trans4osil") options.push_back({"eval_every_rounds", "0"});
    options.insert(options.end(), extra.begin(), extra.end());
    l->set_options(options);
    auto env = suite.make_env(setting, data);
    l->setup({env->observation_space(), env->action_space(), env->horizon()});
    return l;
  }
};

using osil::testing::expect_same_actions;

class Learned : public ::testing::TestWithParam<const char*> {};

// Train, save, load into a fresh learner of the same name: the same actions; the run file's record names the method
// and its trunk; the training summary counts parameters and updates.
TEST_P(Learned, TrainsSavesAndLoadsToIdenticalActions) {
  const std::string name = GetParam();
  Fixture f;
  auto trained = f.learner(name);
  trained->train(f.ctx(tmp(name + "-ckpt")));
  const json summary = trained->training_summary();
  EXPECT_GT(summary.at("updates").get<int64_t>(), 0);
  EXPECT_GT(summary.at("parameters").at("actor").get<int64_t>(), 0);
  EXPECT_EQ(summary.at("env_steps").get<int64_t>() == 0, name == "trans4osil");
  const json config = trained->config();
  EXPECT_EQ(config.at("method"), name);
  EXPECT_EQ(config.at("actor").at("architecture"), name == "cbmrl" ? "gru" : "transformer");
  const std::string dir = tmp(name + "-model");
  trained->save(dir);
  auto loaded = LearnerRegistry::instance().create(name);
  loaded->load(dir);
  EXPECT_EQ(loaded->config().at("actor"), config.at("actor"));
  for (const Demo* d : f.data.split("val_demo")) expect_same_actions(*trained, *loaded, *d);
  // A model of one method is refused by another, by name.
  auto ddt = LearnerRegistry::instance().create("ddt");
  try {
    ddt->load(dir);
    ADD_FAILURE() << "ddt loaded a " << name << " model";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Baselines, Learned, ::testing::Values("dcrl", "cbmrl", "trans4osil"));

// dcrl and cbmrl learn from the task reward alone: every reward in their replay buffers is 0, +10 (a success) or
// -2 (a death), never an imitation term (which would take other values almost everywhere).
TEST(LearnedBaselines, RlBaselinesStoreTheTaskRewardOnly) {
  for (const char* name : {"dcrl", "cbmrl"}) {
    SCOPED_TRACE(name);
    Fixture f;
    f.setting = "single-map/obstacles/coords";  // deaths happen
    f.data = f.suite.generate_dataset(f.setting, 0, "smoke");
    const std::string ckpt = tmp(std::string(name) + "-rewards");
    f.learner(name)->train(f.ctx(ckpt));
    std::ifstream in(ckpt + "/buffers.bin", std::ios::binary);
    ASSERT_TRUE(in) << ckpt;
    std::set<float> values;
    int64_t rows = 0;
    while (in.peek() != EOF) {
      int64_t meta[3];
      in.read(reinterpret_cast<char*>(meta), sizeof meta);
      std::vector<std::vector<float>> parts(5);
      for (auto& part : parts) {
        uint64_t n = 0;
        in.read(reinterpret_cast<char*>(&n), sizeof n);
        part.resize(n);
        in.read(reinterpret_cast<char*>(part.data()), static_cast<std::streamsize>(n * sizeof(float)));
      }
      ASSERT_TRUE(in);
      for (float r : parts[2]) values.insert(r);  // obs, act, rew, next, term
      rows += static_cast<int64_t>(parts[2].size());
    }
    EXPECT_GT(rows, 100);
    for (float r : values) EXPECT_TRUE(r == 0.0f || r == 10.0f || r == -2.0f) << r;
    EXPECT_TRUE(values.count(0.0f));
  }
}

// Trans4OSIL is offline: it trains with an env factory that throws (no learning curve), and its BC loss on a fixed
// batch falls.
TEST(LearnedBaselines, Trans4osilTrainsWithoutAnEnvAndItsLossFalls) {
  Fixture f;
  auto l = f.learner("trans4osil", {{"curve_points", "0"}, {"env_steps", "1200"}});
  TrainContext ctx = f.ctx();
  ctx.make_env = []() -> std::unique_ptr<Env> { throw std::logic_error("trans4osil stepped an environment"); };
  auto& bc = dynamic_cast<Trans4osilLearner&>(*l);
  bc.prepare_synthetic_bc(3, 12, 7);
  const double before = bc.bc_loss_on_first_demos();
  for (int i = 0; i < 200; ++i) bc.bc_update_once();
  EXPECT_LT(bc.bc_loss_on_first_demos(), 0.5 * before);
  ASSERT_NO_THROW(l->train(ctx));
  EXPECT_EQ(l->training_summary().at("updates").get<int64_t>(), 300);  // env_steps x updates_per_step
  EXPECT_EQ(l->training_summary().at("env_steps").get<int64_t>(), 0);
}

// A run resumed from a trans4osil checkpoint ends with the weights of an uninterrupted one.
TEST(LearnedBaselines, Trans4osilResumesExactly) {
  Fixture f;
  const std::string ckpt = tmp("t4o-resume");
  f.learner("trans4osil", {{"env_steps", "200"}})->train(f.ctx(ckpt));
  auto resumed = f.learner("trans4osil");
  resumed->train(f.ctx(ckpt));
  auto whole = f.learner("trans4osil");
  whole->train(f.ctx(tmp("t4o-whole")));
  expect_same_actions(*resumed, *whole, *f.data.split("val_demo")[0]);
  EXPECT_EQ(resumed->training_summary().at("updates"), whole->training_summary().at("updates"));
}

// DDT's own inductive biases are refused by the baselines, by name and with the learners that take them; the
// baselines' own options are refused by ddt.
TEST(LearnedBaselines, DdtOnlyOptionsAreRefusedByName) {
  const std::vector<std::pair<std::string, std::vector<std::pair<std::string, std::string>>>> cases = {
      {"dcrl",
       {{"position_prior", "1"},
        {"bc_weight", "1"},
        {"end_flag", "1"},
        {"recipe", "obstacles"},
        {"reward", "authors"},
        {"attention_scores", "tied-distance"},
        {"eta", "2"}}},
      {"cbmrl", {{"demo_tokens", "state-action"}, {"critic_value_attention", "1"}, {"bc_rows", "nearest"}}},
      {"trans4osil", {{"gamma", "0.9"}, {"num_envs", "4"}, {"task_reward", "task"}, {"critic", "ddt"}}},
      {"ddt", {{"demo_tokens", "state-goal"}, {"bc_target", "sample"}, {"task_reward", "task"}}},
  };
  for (const auto& [name, options] : cases)
    for (const auto& option : options) {
      auto l = LearnerRegistry::instance().create(name);
      try {
        l->set_options({option});
        ADD_FAILURE() << name << " took " << option.first;
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(option.first), std::string::npos) << e.what();
      }
    }
  // Values are checked against the table too.
  auto dcrl = LearnerRegistry::instance().create("dcrl");
  EXPECT_THROW(dcrl->set_options({{"demo_tokens", "actions"}}), InputError);
  EXPECT_NO_THROW(dcrl->set_options({{"demo_tokens", "state-action"}, {"critic", "ddt"}, {"task_reward", "task"}}));
}

// Fair by construction: at each budget a baseline has ddt's sizes, batches, optimiser, run length and updates.
TEST(LearnedBaselines, BaselinesKeepDdtsBudget) {
  for (const char* budget : {"smoke", "quick", "standard", "paper"}) {
    auto ddt = LearnerRegistry::instance().create("ddt");
    ddt->set_budget(parse_budget(budget));
    const json d = ddt->config();
    for (const char* name : {"dcrl", "cbmrl", "trans4osil"}) {
      SCOPED_TRACE(std::string(name) + " " + budget);
      auto l = LearnerRegistry::instance().create(name);
      l->set_budget(parse_budget(budget));
      const json b = l->config();
      for (const char* k : {"batch", "demos_per_batch", "env_steps", "updates_per_step", "lr", "preset"})
        EXPECT_EQ(b.at(k), d.at(k)) << k;
      for (const char* k : {"d_model", "ff", "encoder_layers"}) EXPECT_EQ(b["actor"][k], d["actor"][k]) << k;
      if (std::string(name) != "trans4osil") {
        for (const char* k : {"demo_share", "num_envs", "warmup_steps", "buffer_per_demo", "gamma", "optimizer"})
          EXPECT_EQ(b.at(k), d.at(k)) << k;
        EXPECT_EQ(b["critic"].value("trunk", ""), d["critic"].value("trunk", ""));
        EXPECT_EQ(b["reward"]["variant"], "task-authors");
      }
      if (std::string(name) != "cbmrl") {
        EXPECT_EQ(b["actor"]["attention_layers"], d["actor"]["attention_layers"]);
        EXPECT_EQ(b["actor"]["attention_scores"], "dot-product");
      }
    }
  }
}

}  // namespace
}  // namespace osil::baselines
