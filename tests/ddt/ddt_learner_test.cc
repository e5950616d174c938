// SPDX-License-Identifier: MIT
#include "ddt/ddt_learner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <tuple>

#include "ddt/checkpoint.h"
#include "ddt/n_step.h"
#include "ddt/q_probe.h"
#include "suites/core/error.h"
#include "suites/core/io.h"
#include "suites/core/rng.h"
#include "suites/vpam/vpam_suite.h"
#include "tests/ddt/learner_checks.h"
#include "tests/ddt/tiny_ddt.h"

namespace osil::ddt {
namespace {

namespace fs = std::filesystem;

// A tiny DDT: seconds per run.
DdtConfig tiny(int64_t env_steps) { return tiny_ddt(env_steps); }

struct Fixture {
  explicit Fixture(std::string s = "single-map/no-obstacles/coords") : setting(std::move(s)) {}
  vpam::VpamSuite suite;
  std::string setting;
  Dataset data = suite.generate_dataset(setting, 0, "smoke");
  TrainContext ctx(uint64_t seed, const std::string& ckpt, int n_seen = 4) {
    TrainContext c;
    c.setting = setting;
    c.val_demo = data.split("val_demo");
    const auto seen = data.split("seen");
    c.seen.assign(seen.begin(), seen.begin() + std::min<size_t>(seen.size(), static_cast<size_t>(n_seen)));
    c.make_env = [this] { return suite.make_env(setting, data); };
    c.seed = seed;
    c.checkpoint_dir = ckpt;
    return c;
  }
  std::unique_ptr<DdtLearner> learner(const DdtConfig& c) {
    auto l = std::make_unique<DdtLearner>();
    l->set_config(c);
    auto env = suite.make_env(setting, data);
    l->setup({env->observation_space(), env->action_space(), env->horizon()});
    return l;
  }
  /// c trained to `stop_at` env steps with checkpoints into `ckpt` (as a killed run leaves it), then resumed from
  /// them to c.env_steps: the resumed learner.
  std::unique_ptr<DdtLearner> resumed(const DdtConfig& c, const std::string& ckpt, int64_t stop_at = 150,
                                      uint64_t seed = 5) {
    DdtConfig first = c;
    first.env_steps = stop_at;
    learner(first)->train(ctx(seed, ckpt));
    auto l = learner(c);
    l->train(ctx(seed, ckpt));
    return l;
  }
  /// A tiny learner trained with checkpoints into `ckpt` (critics included), for the Q diagnostics.
  std::unique_ptr<DdtLearner> trained_with_checkpoint(const std::string& ckpt, const DdtConfig& c = tiny(300)) {
    auto l = learner(c);
    l->train(ctx(5, ckpt));
    return l;
  }
};

uint64_t params_hash(const Actor& a) {
  uint64_t h = 0xCBF29CE484222325ull;
  for (const auto& p : a->parameters()) {
    const torch::Tensor t = p.detach().contiguous();
    h = fnv1a64(std::string_view(static_cast<const char*>(t.data_ptr()), t.numel() * sizeof(float)), h);
  }
  return h;
}

using osil::testing::expect_same_actions;

// Edits a saved model's or checkpoint's JSON file, then expects load() to refuse the folder with an InputError
// whose message contains `needle` (a named refusal, not a torch error).
void expect_load_refused_after_edit(Fixture& f, const std::string& dir, const std::string& file,
                                    const std::function<void(json&)>& edit, const std::string& needle) {
  json j = read_json_file(dir + "/" + file);
  edit(j);
  if (file == "state.json") seal_checkpoint_state(j);  // an edit, not a corruption: the checksum is renewed
  write_json_file(dir + "/" + file, j);
  try {
    f.learner(tiny(300))->load(dir);
    ADD_FAILURE() << "'" << dir << "' was loaded after the edit of " << file;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

// Episodes in one training-outcome tally (a curve point's "train" or "train_mean", a checkpoint's *_outcomes).
int64_t tallied_episodes(const json& tally) {
  int64_t n = 0;
  for (const char* cond : {"undisturbed", "disturbed"})
    for (const char* out : {"success", "death", "timeout"}) n += tally.at(cond).at(out).get<int64_t>();
  return n;
}

// The learning-curve points a run at `run_path` logged (run_path + ".curve.jsonl"), one JSON object each.
std::vector<json> curve_points(const std::string& run_path) {
  std::ifstream in(run_path + ".curve.jsonl");
  EXPECT_TRUE(in) << "no learning curve at " << run_path;
  std::vector<json> points;
  for (std::string line; std::getline(in, line);) points.push_back(json::parse(line));
  return points;
}

std::string tmp_path(const std::string& name) {
  return (fs::temp_directory_path() / ("osil-ddt-" + std::to_string(::getpid())) / name).string();
}

std::string tmp(const std::string& name) {  // the path, emptied
  const std::string d = tmp_path(name);
  fs::remove_all(d);
  return d;
}

TEST(DdtLearner, SameSeedSameWeightsGoldenHash) {
  Fixture f;
  auto a = f.learner(tiny(400)), b = f.learner(tiny(400)), c = f.learner(tiny(400));
  a->train(f.ctx(7, ""));
  b->train(f.ctx(7, ""));
  c->train(f.ctx(8, ""));
  EXPECT_GT(a->stats().updates, 50);
  EXPECT_EQ(params_hash(a->actor()), params_hash(b->actor()));
  EXPECT_NE(params_hash(a->actor()), params_hash(c->actor()));
  // Golden value: a change in the network, the update, the reward, the env or the data changes it. Update it
  // deliberately and say why in the commit. It holds for OpenBLAS's AVX2 (Haswell) kernels, which ./osil-bench
  // pins (OPENBLAS_CORETYPE=Haswell); the AVX-512 ones sum in another order and give another value.
  // 0x8ccedeb3fca72498 before the val splits, the Prim default and passing rays; it still holds on
  // "single-map/no-obstacles/coords:maze=dfs,collinear_rays=block" (the first 4 seen demos are the same).
  EXPECT_EQ(params_hash(a->actor()), 0xff97c993c0fa1f4cull)
      << std::hex << params_hash(a->actor()) << " (run through ./osil-bench test, which pins the BLAS kernels)";
}

TEST(DdtLearner, ResumedEqualsUninterrupted) {
  Fixture f;
  const std::string ckpt = tmp("resume");
  // With the curriculum on, so that its per-demo record is part of what must survive the checkpoint; and with the
  // quick preset's deviations (tied-distance scores, one critic trunk), so that their path is covered too.
  const auto cfg = [](int64_t steps) {
    DdtConfig c = tiny(steps);
    c.curriculum = true;
    c.actor.tied_distance = c.critic.tied_distance = true;
    c.critic.shared_trunk = true;
    c.actor.dropout = c.critic.dropout = 0.1;  // its masks come from the checkpointed generator
    return c;
  };
  auto first = f.learner(cfg(300));
  first->train(f.ctx(3, ckpt));  // stops at 300 env steps and leaves a checkpoint, as a killed run would
  ASSERT_TRUE(fs::exists(ckpt + "/state.json"));
  auto resumed = f.learner(cfg(600));
  resumed->train(f.ctx(3, ckpt));  // picks up the checkpoint and continues to 600
  auto straight = f.learner(cfg(600));
  straight->train(f.ctx(3, ""));
  EXPECT_EQ(resumed->stats().env_steps, straight->stats().env_steps);
  EXPECT_EQ(resumed->stats().updates, straight->stats().updates);
  EXPECT_EQ(params_hash(resumed->actor()), params_hash(straight->actor()));
}

// keep=best-val: the training is keep=final's, the model is the actor of the curve's first best val point, and a
// checkpoint loaded for scoring gives that actor too; a run resumed to a longer budget goes on from the final weights.
TEST(DdtLearner, KeepBestValKeepsTheActorOfTheBestCurvePoint) {
  Fixture f;
  DdtConfig c = tiny(400);
  c.eval_every_rounds = 1;
  c.eval_demos = 1;
  const std::string final_ckpt = tmp("keep-final"), kept_ckpt = tmp("keep-best");
  auto final_run = f.learner(c);
  final_run->train(f.ctx(5, final_ckpt));
  c.keep_best_val = true;
  auto kept_run = f.learner(c);
  kept_run->train(f.ctx(5, kept_ckpt));
  const std::vector<json> a = curve_points(final_ckpt), b = curve_points(kept_ckpt);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GE(a.size(), 2u);
  size_t best = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    for (const char* k : {"env_steps", "seen_success", "val_success", "critic_loss"}) EXPECT_EQ(a[i][k], b[i][k]) << k;
    if (a[i]["val_success"].get<double>() >= a[best]["val_success"].get<double>()) best = i;  // last of equals
  }
  EXPECT_FALSE(a.back().contains("kept"));
  ASSERT_TRUE(b.back().contains("kept"));
  EXPECT_EQ(b.back()["kept"]["env_steps"], a[best]["env_steps"]);
  EXPECT_EQ(b.back()["kept"]["val_success"], a[best]["val_success"]);
  const bool kept_last = best + 1 == a.size();
  EXPECT_EQ(params_hash(kept_run->actor()) == params_hash(final_run->actor()), kept_last);
  auto loaded = f.learner(c);
  loaded->load(kept_ckpt);
  EXPECT_EQ(params_hash(loaded->actor()), params_hash(kept_run->actor()));
  // Resumed to 600 env steps, it equals an uninterrupted keep=best-val run of 600.
  DdtConfig longer = c;
  longer.env_steps = 600;
  auto resumed = f.learner(longer);
  resumed->train(f.ctx(5, kept_ckpt));
  auto straight = f.learner(longer);
  straight->train(f.ctx(5, ""));
  EXPECT_EQ(params_hash(resumed->actor()), params_hash(straight->actor()));
}

// A best_actor.pt of another network, or one torch cannot read, is an input error both where a run resumes and
// where run --model loads it. The checkpoint's checksums are re-recorded, as if it had been written so: a file that
// merely differs from its checksum is caught before (ACorruptCheckpointIsMovedAsideAndTrainingStartsOver).
TEST(DdtLearner, KeptActorOfAnotherNetworkOrUnreadableIsRefused) {
  Fixture f;
  DdtConfig c = tiny(400);
  c.eval_every_rounds = 1;
  c.eval_demos = 1;
  c.keep_best_val = true;
  const std::string ckpt = tmp("keep-damaged");
  f.learner(c)->train(f.ctx(5, ckpt));
  const fs::path kept = fs::path(ckpt) / "best_actor.pt";
  ASSERT_TRUE(fs::exists(kept));
  DdtConfig longer = c;
  longer.env_steps = 600;
  const auto reseal = [&] {
    json st = read_json_file(ckpt + "/state.json");
    st["files"]["best_actor.pt"] = file_checksum(kept);
    seal_checkpoint_state(st);
    write_json_file(ckpt + "/state.json", st);
  };
  torch::save(std::vector<torch::Tensor>{torch::zeros({3})}, kept.string());  // one tensor: not this actor's
  reseal();
  EXPECT_THROW(f.learner(c)->load(ckpt), InputError);
  EXPECT_THROW(f.learner(longer)->train(f.ctx(5, ckpt)), InputError);
  ASSERT_TRUE(fs::exists(kept)) << "a refused checkpoint stays where it is";
  { std::ofstream(kept, std::ios::binary | std::ios::trunc) << "not a torch file"; }
  reseal();
  EXPECT_THROW(f.learner(c)->load(ckpt), InputError);
  EXPECT_THROW(f.learner(longer)->train(f.ctx(5, ckpt)), InputError);
}

// A resumed run's timing covers its whole training: the checkpoint carries the time spent so far.
TEST(DdtLearner, ResumedRunKeepsItsTimeSpent) {
  Fixture f;
  const std::string ckpt = tmp("resume-time");
  f.learner(tiny(300))->train(f.ctx(3, ckpt));
  json st = read_json_file(ckpt + "/state.json");
  ASSERT_TRUE(st.contains("time_s"));
  st["time_s"]["update"] = 1e6;  // as if the first part had taken that long
  seal_checkpoint_state(st);
  write_json_file(ckpt + "/state.json", st);
  auto resumed = f.learner(tiny(600));
  resumed->train(f.ctx(3, ckpt));
  EXPECT_GE(resumed->stats().update_s, 1e6);
  EXPECT_LT(resumed->stats().update_s, 1e6 + 3600);
}

TEST(DdtLearner, CheckpointOfAnotherConfigurationIsRefused) {
  Fixture f;
  const std::string ckpt = tmp("other");
  f.learner(tiny(200))->train(f.ctx(3, ckpt));
  DdtConfig other = tiny(200);
  other.lr = 0.5;
  EXPECT_THROW(f.learner(other)->train(f.ctx(3, ckpt)), InputError);
}

TEST(DdtLearner, CheckpointHoldsFilledRowsOnly) {
  Fixture f;
  const std::string ckpt = tmp("rows");
  f.learner(tiny(200))->train(f.ctx(3, ckpt));
  // 4 demos x 2000 rows of 24 floats would be 768 kB; ~200 transitions are a few kB.
  EXPECT_LT(fs::file_size(fs::path(ckpt) / "buffers.bin"), 64u * 1024u);
}

// The first buffer's size field (after its capacity) in a checkpoint's buffers.bin; returns the old value.
int64_t set_first_buffer_size(const std::string& ckpt, int64_t value) {
  std::fstream io(fs::path(ckpt) / "buffers.bin", std::ios::in | std::ios::out | std::ios::binary);
  int64_t old = 0;
  io.seekg(sizeof(int64_t));
  io.read(reinterpret_cast<char*>(&old), sizeof old);
  io.seekp(sizeof(int64_t));
  io.write(reinterpret_cast<const char*>(&value), sizeof value);
  return old;
}

void flip_byte(const fs::path& p, size_t at) {
  std::fstream io(p, std::ios::in | std::ios::out | std::ios::binary);
  io.seekg(static_cast<std::streamoff>(at));
  char c = 0;
  io.read(&c, 1);
  io.seekp(static_cast<std::streamoff>(at));
  c = static_cast<char>(c ^ 0x10);
  io.write(&c, 1);
}

// A truncated, bit-flipped or incomplete checkpoint is recognised by its checksums, moved aside to <dir>.corrupt,
// and training starts over: the run ends where an uninterrupted one does.
TEST(DdtLearner, ACorruptCheckpointIsMovedAsideAndTrainingStartsOver) {
  Fixture f;
  auto straight = f.learner(tiny(400));
  straight->train(f.ctx(3, ""));
  const std::vector<std::pair<std::string, std::function<void(const std::string&)>>> damages = {
      {"a bit flipped in the actor's weights",
       [](const std::string& d) {
         const fs::path p = fs::path(d) / "actor.pt";
         flip_byte(p, fs::file_size(p) - 200);
       }},
      {"buffers.bin truncated",
       [](const std::string& d) {
         const fs::path p = fs::path(d) / "buffers.bin";
         fs::resize_file(p, fs::file_size(p) / 2);
       }},
      {"a buffer size out of range", [](const std::string& d) { set_first_buffer_size(d, int64_t{1} << 30); }},
      {"state.json truncated",
       [](const std::string& d) {
         const fs::path p = fs::path(d) / "state.json";
         fs::resize_file(p, fs::file_size(p) / 2);
       }},
      {"a number in state.json changed",
       [](const std::string& d) {
         json st = read_json_file(d + "/state.json");
         st["updates"] = st["updates"].get<int64_t>() + 1;
         write_json_file(d + "/state.json", st);
       }},
      {"critics.pt missing", [](const std::string& d) { fs::remove(fs::path(d) / "critics.pt"); }},
  };
  for (const auto& [what, damage] : damages) {
    SCOPED_TRACE(what);
    const std::string ckpt = tmp("corrupt");
    fs::remove_all(ckpt + ".corrupt");
    f.learner(tiny(200))->train(f.ctx(3, ckpt));
    damage(ckpt);
    auto resumed = f.learner(tiny(400));
    ASSERT_NO_THROW(resumed->train(f.ctx(3, ckpt)));
    EXPECT_TRUE(fs::exists(ckpt + ".corrupt")) << "the damaged checkpoint is kept for inspection";
    EXPECT_EQ(resumed->stats().env_steps, straight->stats().env_steps);
    EXPECT_EQ(params_hash(resumed->actor()), params_hash(straight->actor()));
    EXPECT_NO_THROW(read_checkpoint_state(ckpt));  // the new checkpoint is whole
  }
}

// A kill between the two renames of a checkpoint write leaves only <dir>.old: the resume takes it.
TEST(DdtLearner, ResumeTakesThePreviousCheckpointLeftByAKillDuringTheSwap) {
  Fixture f;
  const std::string ckpt = tmp("swap");
  fs::remove_all(ckpt + ".old");
  f.learner(tiny(300))->train(f.ctx(3, ckpt));
  fs::rename(ckpt, ckpt + ".old");
  auto resumed = f.learner(tiny(600));
  resumed->train(f.ctx(3, ckpt));
  auto straight = f.learner(tiny(600));
  straight->train(f.ctx(3, ""));
  EXPECT_FALSE(fs::exists(ckpt + ".old"));
  EXPECT_EQ(params_hash(resumed->actor()), params_hash(straight->actor()));
}

// Checkpoints written before checksums were recorded still resume, and their bad buffers are still refused by name.
TEST(DdtLearner, AnUncheckedCheckpointIsStillCheckedForRange) {
  Fixture f;
  const std::string ckpt = tmp("unchecked");
  f.learner(tiny(200))->train(f.ctx(3, ckpt));
  json st = read_json_file(ckpt + "/state.json");
  st.erase("checksum");
  st.erase("files");
  write_json_file(ckpt + "/state.json", st);
  const int64_t size = set_first_buffer_size(ckpt, int64_t{1} << 30);
  EXPECT_THROW(f.learner(tiny(400))->train(f.ctx(3, ckpt)), InputError);
  set_first_buffer_size(ckpt, size);
  auto resumed = f.learner(tiny(400));
  resumed->train(f.ctx(3, ckpt));
  auto straight = f.learner(tiny(400));
  straight->train(f.ctx(3, ""));
  EXPECT_EQ(params_hash(resumed->actor()), params_hash(straight->actor()));
}

// A saved model's weights carry a checksum: a damaged model is refused by name, never scored.
TEST(DdtLearner, ACorruptModelOrCheckpointIsRefusedByNameWhenLoaded) {
  Fixture f;
  auto a = f.learner(tiny(200));
  const std::string ckpt = tmp("model-ckpt");
  a->train(f.ctx(3, ckpt));
  const std::string model = tmp("model");
  a->save(model);
  const fs::path weights = fs::path(model) / "actor.pt";
  flip_byte(weights, fs::file_size(weights) - 200);
  try {
    f.learner(tiny(200))->load(model);
    ADD_FAILURE() << "a bit-flipped model was loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(weights.string()), std::string::npos) << e.what();
  }
  const fs::path critics = fs::path(ckpt) / "critics.pt";
  flip_byte(critics, fs::file_size(critics) / 2);
  try {
    f.learner(tiny(200))->load(ckpt);
    ADD_FAILURE() << "a bit-flipped checkpoint was loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(critics.string()), std::string::npos) << e.what();
  }
}

TEST(DdtLearner, SaveLoadRoundTripGivesTheSameActions) {
  Fixture f;
  auto a = f.learner(tiny(300));
  a->train(f.ctx(5, ""));
  const std::string dir = tmp("model");
  a->save(dir);
  auto b = f.learner(tiny(300));
  b->load(dir);
  const Demo& demo = *f.data.split("new_demo")[0];
  expect_same_actions(*a, *b, demo);
  // The model's own configuration decides the actor: a learner set up with another size loads it all the same.
  DdtConfig other = tiny(300);
  other.actor.d_model = 32;
  other.lr = 0.5;
  auto c = f.learner(other);
  c->load(dir);
  expect_same_actions(*a, *c, demo);
  EXPECT_THROW(f.learner(tiny(300))->load(tmp("missing")), InputError);
  // A model trained with a network option, loaded by a learner configured without it, acts the same.
  const auto trained_then_loaded = [&](const DdtConfig& trained_with, const std::string& name) {
    auto trained = f.learner(trained_with);
    trained->train(f.ctx(5, ""));
    trained->save(tmp(name));
    auto loaded = f.learner(tiny(300));
    loaded->load(tmp_path(name));
    expect_same_actions(*trained, *loaded, demo);
    return loaded;
  };
  // Normalised observations: the model brings its box along.
  DdtConfig boxed = tiny(300);
  boxed.actor.normalize_obs = boxed.critic.normalize_obs = true;
  EXPECT_NE(trained_then_loaded(boxed, "boxed")->config().dump().find("box-normalised"), std::string::npos);
  // Dropout: a loaded model acts without it (as the authors evaluate) and records its rate.
  DdtConfig dropped = tiny(300);
  dropped.actor.dropout = dropped.critic.dropout = 0.2;
  const auto loaded = trained_then_loaded(dropped, "dropout");
  EXPECT_FALSE(loaded->actor()->is_training());
  EXPECT_DOUBLE_EQ(loaded->config()["actor"].value("dropout", 0.0), 0.2);
  // The end-of-demo mark: the loaded value encoders read it as the trained ones did.
  DdtConfig flagged = tiny(300);
  flagged.actor.end_flag = flagged.critic.end_flag = true;
  EXPECT_TRUE(trained_then_loaded(flagged, "end-flag")->ddt_config().actor.end_flag);
  // A model of the older network layout (no "network_format" field) is refused by name, not by a torch error.
  expect_load_refused_after_edit(
      f, dir, "config.json", [](json& j) { j.erase("network_format"); }, "network format 1");
}

// eval_policy=sample: the imitator acts with policy samples whose noise is a function of the demo and of the
// episode index only (reproducible), unlike the mean; the option is evaluation-only, so a checkpoint resumes across
// it.
TEST(DdtLearner, EvalPolicySampleIsSeededPerEpisodeAndCheckpointsResumeAcrossIt) {
  Fixture f;
  const std::string ckpt = tmp("eval-policy-ckpt");
  auto a = f.learner(tiny(300));
  a->train(f.ctx(5, ckpt));
  DdtConfig sc = tiny(300);
  sc.eval_sample = true;
  auto b = f.learner(sc);
  b->train(f.ctx(5, ckpt));  // resumes the finished checkpoint: no "another configuration" refusal
  EXPECT_EQ(b->stats().updates, a->stats().updates);
  EXPECT_EQ(b->config().value("eval_policy", ""), "sample");
  const Demo& demo = *f.data.split("new_demo")[0];
  const auto actions = [&](Imitator& im, int episodes) {
    std::vector<float> out;
    float x[2];
    for (int e = 0; e < episodes; ++e) {
      im.reset();
      for (int t = 0; t < demo.length; ++t) {
        im.act(demo.state(t, 10), x);
        out.insert(out.end(), x, x + 2);
      }
    }
    return out;
  };
  auto mean = a->imitator(demo), s1 = b->imitator(demo), s2 = b->imitator(demo);
  const std::vector<float> m = actions(*mean, 2), x = actions(*s1, 2), y = actions(*s2, 2);
  EXPECT_EQ(x, y);  // the same demo and episode index: the same samples
  const size_t half = x.size() / 2;
  EXPECT_NE(std::vector<float>(x.begin(), x.begin() + half), std::vector<float>(x.begin() + half, x.end()));
  double spread = 0;
  for (size_t i = 0; i < m.size(); ++i) {
    spread += std::abs(x[i] - m[i]);
    EXPECT_LE(std::abs(x[i]), 1.2f + 1e-6f);  // squashed into the action box
  }
  EXPECT_GT(spread / static_cast<double>(m.size()), 1e-3);
  EXPECT_EQ(actions(*mean, 2), m);  // the mean ignores resets
  auto bad = std::make_unique<DdtLearner>();
  EXPECT_THROW(bad->set_options({{"eval_policy", "noisy"}}), InputError);
}

// The temperature chases the target entropy: an unreachable target (above the entropy of the uniform policy on the
// 1.2-scaled square, log 5.76 = 1.75 nats) drives it up, the paper's -|A| drives it down from its initial 0.2.
TEST(DdtLearner, TargetEntropyOptionMovesTheTemperatureAndBadExplorationOptionsAreRefused) {
  Fixture f;
  const auto final_alpha = [&](const std::vector<std::pair<std::string, std::string>>& options) {
    auto l = std::make_unique<DdtLearner>();
    l->set_budget(Budget{"smoke"});
    l->set_options(options);
    DdtConfig c = tiny(600);
    c.target_entropy = l->ddt_config().target_entropy;
    l->set_config(c);
    auto env = f.suite.make_env(f.setting, f.data);
    l->setup({env->observation_space(), env->action_space(), env->horizon()});
    l->train(f.ctx(5, ""));
    return std::pair(l->stats().alpha, l->config());
  };
  const auto [wide, wide_config] = final_alpha({{"target_entropy", "5"}});
  const auto [paper, paper_config] = final_alpha({});
  EXPECT_GT(wide, 0.2);
  EXPECT_LT(paper, 0.2);
  EXPECT_EQ(wide_config.dump().find("\"target_entropy\":5") != std::string::npos, true) << wide_config.dump();
  EXPECT_NE(paper_config.dump().find("\"target_entropy\":\"-|A|\""), std::string::npos) << paper_config.dump();
  DdtLearner bad;
  EXPECT_THROW(bad.set_options({{"target_entropy", "wide"}}), InputError);
  EXPECT_THROW(bad.set_options({{"target_entropy", "1e9"}}), InputError);
  EXPECT_THROW(bad.set_options({{"start_noise", "0.9"}}), InputError);  // would start inside walls
}

// A configuration that reads the agent's position is refused, at setup, on a task whose observation has none.
void expect_refused_without_coordinates(Fixture& f, const DdtConfig& c) {
  const std::string no_coords = "single-map/no-obstacles/no-coords";
  const Dataset data = f.suite.generate_dataset(no_coords, 0, "smoke");
  auto env = f.suite.make_env(no_coords, data);
  DdtLearner blind;
  blind.set_config(c);
  EXPECT_THROW(blind.setup({env->observation_space(), env->action_space(), env->horizon()}), InputError);
}

// The position prior finds the agent's position by the observation's names, travels with a saved model, and is
// refused where the observation has no position.
TEST(DdtLearner, PositionPriorReadsTheCoordinatesAndRoundTrips) {
  Fixture f;
  DdtConfig c = tiny(300);
  c.actor.position_prior = c.critic.position_prior = 1.0;
  auto l = f.learner(c);
  EXPECT_EQ(l->ddt_config().actor.position_dims, (std::vector<int64_t>{8, 9}));  // after the 8 rays
  l->train(f.ctx(5, ""));
  const std::string dir = tmp("prior");
  l->save(dir);
  auto m = f.learner(tiny(300));
  m->load(dir);
  EXPECT_EQ(m->ddt_config().actor.position_prior, 1.0);
  expect_same_actions(*l, *m, *f.data.split("new_demo")[0]);
  expect_refused_without_coordinates(f, c);
}

// render --q-probe reads the critics of a training checkpoint: loaded, they give the trained learner's values; a
// model folder (the actor only) has none.
TEST(DdtLearner, QValuesComeFromACheckpointsCritics) {
  Fixture f;
  const std::string ckpt = tmp("q-ckpt");
  auto a = f.trained_with_checkpoint(ckpt);
  const Demo& demo = *f.data.split("new_demo")[0];
  const std::vector<float> moves = {1, 0, 0, 1, -1, 0, 0, -1, 0, 0};
  std::vector<float> qa, qb, none;
  ASSERT_TRUE(a->q_values(demo, demo.state(1, 10), moves, &qa));
  ASSERT_EQ(qa.size(), 5u);
  auto b = f.learner(tiny(300));
  b->load(ckpt);
  ASSERT_TRUE(b->q_values(demo, demo.state(1, 10), moves, &qb));
  for (size_t i = 0; i < qa.size(); ++i) {
    EXPECT_TRUE(std::isfinite(qa[i]));
    EXPECT_EQ(qa[i], qb[i]) << "move " << i;
  }
  EXPECT_NE(qa[0], qa[2]);  // the action reaches the value
  expect_same_actions(*a, *b, demo);
  const std::string model = tmp("q-model");
  a->save(model);
  auto c = f.learner(tiny(300));
  c->load(model);
  EXPECT_FALSE(c->q_values(demo, demo.state(1, 10), moves, &none));
  EXPECT_THROW(a->q_values(demo, demo.state(1, 10), {1, 0, 0}, &none), InputError);  // not whole actions
}

// critic_value_attention: the critic's value tokens attend to each other (the authors' critic encoder); a training
// checkpoint records it, so its loaded critics give the trained learner's values, and it is the critic's alone.
TEST(DdtLearner, CriticValueAttentionIsRecordedAndReloadedWithTheCritics) {
  Fixture f;
  DdtConfig c = tiny(300);
  c.critic.value_attention_layers = 2;
  const std::string ckpt = tmp("value-attention-ckpt");
  auto a = f.trained_with_checkpoint(ckpt, c);
  EXPECT_EQ(a->config()["critic"].value("value_attention_layers", 0), 2);
  EXPECT_FALSE(a->config()["actor"].contains("value_attention_layers"));
  auto b = f.learner(tiny(300));
  b->load(ckpt);
  EXPECT_EQ(b->ddt_config().critic.value_attention_layers, 2);
  const Demo& demo = *f.data.split("new_demo")[0];
  const std::vector<float> moves = {1, 0, 0, 1, -1, 0};
  std::vector<float> qa, qb;
  ASSERT_TRUE(a->q_values(demo, demo.state(1, 10), moves, &qa));
  ASSERT_TRUE(b->q_values(demo, demo.state(1, 10), moves, &qb));
  ASSERT_EQ(qa.size(), 3u);
  for (size_t i = 0; i < qa.size(); ++i) EXPECT_EQ(qa[i], qb[i]) << "move " << i;
  expect_same_actions(*a, *b, demo);
  // A checkpoint whose actor claims it is refused by name.
  expect_load_refused_after_edit(
      f, ckpt, "state.json", [](json& j) { j["config"]["actor"]["value_attention_layers"] = 1; },
      "value self-attention");
  DdtLearner bad;
  EXPECT_THROW(bad.set_options({{"critic_value_attention", "-1"}}), InputError);
  EXPECT_THROW(bad.set_options({{"critic_value_attention", "two"}}), InputError);
}

// eval_policy=q-select acts with the mean action unless a probe move's Q beats it by more than the margin, then the
// best probe; it needs a checkpoint's critics.
TEST(DdtLearner, QSelectTakesTheBestProbeOnlyWhenTheCriticsRateItClearlyHigher) {
  Fixture f;
  const std::string ckpt = tmp("qsel-ckpt");
  auto trained = f.trained_with_checkpoint(ckpt);
  const Demo& demo = *f.data.split("new_demo")[0];
  DdtConfig qc = tiny(300);
  qc.eval_q_select = true;
  qc.q_select_margin = 0;
  auto greedy = f.learner(qc);
  greedy->load(ckpt);
  qc.q_select_margin = 1e6;
  auto cautious = f.learner(qc);
  cautious->load(ckpt);
  auto mean = f.learner(tiny(300));
  mean->load(ckpt);
  auto ig = greedy->imitator(demo), ic = cautious->imitator(demo), im = mean->imitator(demo);
  const std::vector<float> probes = planar_probe_moves();
  int took_probe = 0;
  for (int t = 0; t < demo.length; ++t) {
    const float* obs = demo.state(t, 10);
    float g[2], c[2], m[2];
    ig->act(obs, g);
    ic->act(obs, c);
    im->act(obs, m);
    EXPECT_EQ(c[0], m[0]);  // an unreachable margin: always the mean action
    EXPECT_EQ(c[1], m[1]);
    std::vector<float> q;
    ASSERT_TRUE(mean->q_values(demo, obs, {m[0], m[1], g[0], g[1]}, &q));
    EXPECT_GE(q[1], q[0] - 1e-5f) << "step " << t;  // with margin 0 the choice is never rated below the mean
    if (g[0] == m[0] && g[1] == m[1]) continue;
    ++took_probe;
    bool is_probe = false;  // anything but the mean action is one of the planar probe moves
    for (size_t i = 0; i < probes.size(); i += 2) is_probe |= g[0] == probes[i] && g[1] == probes[i + 1];
    EXPECT_TRUE(is_probe) << "step " << t;
  }
  EXPECT_GT(took_probe, 0);  // a barely trained critic prefers some probe somewhere
  EXPECT_NE(greedy->evaluation_actions().find("probe"), std::string::npos);
  const std::string model = tmp("qsel-model");
  trained->save(model);
  auto no_critic = f.learner(qc);
  no_critic->load(model);
  EXPECT_THROW(no_critic->imitator(demo), InputError);
  DdtLearner bad;
  EXPECT_THROW(bad.set_options({{"q_select_margin", "-1"}}), InputError);
}

// timeouts=terminal (the authors' rule) stores a time-out as terminal; the default bootstraps it. Recorded in the
// configuration only when set, so the default's configuration (and every existing cell id) is unchanged.
TEST(DdtLearner, TimeoutsOptionDecidesWhatATimeOutStores) {
  DdtLearner authors, ours;
  authors.set_budget(Budget{"quick"});
  authors.set_options({{"timeouts", "terminal"}});
  ours.set_budget(Budget{"quick"});
  EXPECT_TRUE(authors.ddt_config().stores_terminal(false, true));
  EXPECT_FALSE(ours.ddt_config().stores_terminal(false, true));
  EXPECT_TRUE(ours.ddt_config().stores_terminal(true, false));
  EXPECT_FALSE(ours.ddt_config().stores_terminal(false, false));
  EXPECT_EQ(authors.config().value("timeouts", ""), "terminal");
  EXPECT_FALSE(ours.config().contains("timeouts"));
  EXPECT_THROW(ours.set_options({{"timeouts", "never"}}), InputError);
}

// A default-off exploration option: two trainings with it are identical and differ from one without it (same
// seed), so the option acts and stays deterministic. Returns the configurations of the option's and the plain run.
std::pair<json, json> expect_option_changes_training(Fixture& f, const DdtConfig& with_option) {
  auto a = f.learner(with_option), b = f.learner(with_option), plain = f.learner(tiny(400));
  a->train(f.ctx(7, ""));
  b->train(f.ctx(7, ""));
  plain->train(f.ctx(7, ""));
  EXPECT_EQ(params_hash(a->actor()), params_hash(b->actor()));
  EXPECT_NE(params_hash(a->actor()), params_hash(plain->actor()));
  return {a->config(), plain->config()};
}

// The default-off training options, each: it changes training and stays deterministic; off, it is absent from the
// configuration (so older configuration hashes and the golden hash above hold); bad values are refused.
TEST(DdtLearner, DefaultOffOptionsChangeTrainingDeterministically) {
  struct Case {
    std::string key, setting;
    std::function<void(DdtConfig&)> set;
    std::function<void(const json&)> check;
    std::vector<std::pair<std::string, std::string>> bad;
  };
  const std::vector<Case> cases = {
      // Stalled episodes end as deaths.
      {"stall_end",
       "single-map/no-obstacles/coords",
       [](DdtConfig& c) { c.stall_end = 3; },
       [](const json& j) { EXPECT_EQ(j.value("stall_end", 0), 3); },
       {{"stall_end", "-1"}, {"stall_end", "1001"}, {"stall_end", "soon"}}},
      // A share of the training episodes acting with the mean action.
      {"mean_rollouts",
       "single-map/no-obstacles/coords",
       [](DdtConfig& c) { c.mean_rollouts = 0.5; },
       [](const json& j) { EXPECT_DOUBLE_EQ(j.value("mean_rollouts", 0.0), 0.5); },
       {{"mean_rollouts", "1.5"}, {"mean_rollouts", "-0.1"}, {"mean_rollout_n_step", "-1"}}},
      // Dropout in every training forward (the authors' 0.1); a network's setting, so it sits in "actor"/"critic".
      {"dropout",
       "single-map/no-obstacles/coords",
       [](DdtConfig& c) { c.actor.dropout = c.critic.dropout = 0.1; },
       [](const json& j) {
         EXPECT_DOUBLE_EQ(j["actor"].value("dropout", 0.0), 0.1);
         EXPECT_DOUBLE_EQ(j["critic"].value("dropout", 0.0), 0.1);
       },
       {{"dropout", "1"}, {"dropout", "-0.1"}, {"dropout", "much"}}},
      // The demo's last step marked in every value token; a network's setting, so it sits in "actor"/"critic".
      {"end_flag",
       "single-map/no-obstacles/coords",
       [](DdtConfig& c) { c.actor.end_flag = c.critic.end_flag = true; },
       [](const json& j) {
         EXPECT_TRUE(j["actor"].value("end_flag", false));
         EXPECT_TRUE(j["critic"].value("end_flag", false));
       },
       {{"end_flag", "2"}, {"end_flag", "yes"}}},
      // Behaviour cloning on the demo rows, Q-filtered.
      {"bc_weight",
       "single-map/no-obstacles/coords",
       [](DdtConfig& c) { c.bc_weight = 2; },
       [](const json& j) {
         EXPECT_DOUBLE_EQ(j["bc_weight"].value("weight", 0.0), 2.0);
         EXPECT_EQ(j["bc_weight"].value("filter", ""), "q");
       },
       {{"bc_weight", "-1"}, {"bc_weight", "lots"}}},
      // The same on every row, toward the nearest demo step's action; bc_rows alone clones nothing and is refused.
      {"bc_weight",
       "single-map/no-obstacles/coords",
       [](DdtConfig& c) {
         c.bc_weight = 2;
         c.bc_nearest_rows = true;
       },
       [](const json& j) { EXPECT_EQ(j["bc_weight"].value("rows", ""), "nearest"); },
       {{"bc_rows", "all"}, {"bc_rows", "nearest"}}},
      // Self-attention over the critic's value tokens (the authors' critic encoder); the actor keeps none.
      {"critic_value_attention",
       "single-map/no-obstacles/coords",
       [](DdtConfig& c) { c.critic.value_attention_layers = 1; },
       [](const json& j) {
         EXPECT_EQ(j["critic"].value("value_attention_layers", 0), 1);
         EXPECT_FALSE(j["actor"].contains("value_attention_layers"));
       },
       {{"critic_value_attention", "65"}}},
      // A share of the training episodes with the setting's disturbance (the authors' Meta-World: 10%).
      {"disturbed_episodes",
       "single-map/obstacles/coords",
       [](DdtConfig& c) { c.disturbed_episodes = 0.5; },
       [](const json& j) { EXPECT_DOUBLE_EQ(j.value("disturbed_episodes", 1.0), 0.5); },
       {{"disturbed_episodes", "1.5"}, {"disturbed_episodes", "-0.1"}}},
      // n-step returns in the replay rows.
      {"n_step",
       "single-map/no-obstacles/coords",
       [](DdtConfig& c) { c.n_step = 3; },
       [](const json& j) { EXPECT_EQ(j.value("n_step", 0), 3); },
       {{"n_step", "0"}}},
  };
  for (const Case& k : cases) {
    SCOPED_TRACE(k.key);
    Fixture f(k.setting);
    DdtConfig c = tiny(400);
    k.set(c);
    const auto [with, plain] = expect_option_changes_training(f, c);
    k.check(with);
    EXPECT_FALSE(plain.contains(k.key));
    for (const auto& [key, value] : k.bad) {
      DdtLearner bad;
      EXPECT_THROW(bad.set_options({{key, value}}), InputError) << key << "=" << value;
    }
  }
}

// The learning curve logs every training episode once, by condition and outcome, those started in the first quarter
// of their demo apart, and the obstacles met and passed.
TEST(DdtLearner, CurveLogsTrainingOutcomesAndObstaclesPassed) {
  Fixture f("single-map/obstacles/coords:obstacle_probability=0.5");
  const std::string ckpt = tmp("outcomes");
  DdtConfig c = tiny(400);
  c.eval_every_rounds = 1;
  c.eval_demos = 1;
  auto l = f.learner(c);
  l->train(f.ctx(5, ckpt));
  const std::vector<json> points = curve_points(ckpt);
  ASSERT_FALSE(points.empty()) << "no learning curve";
  int64_t episodes = 0, disturbed = 0, ahead = 0, passed = 0, early = 0;
  for (const json& point : points) {
    const json& t = point.at("train");
    for (const char* out : {"success", "death", "timeout"})
      early += t.at("first_quarter_starts").at(out).get<int64_t>();
    for (const char* cond : {"undisturbed", "disturbed"})
      for (const char* out : {"success", "death", "timeout"}) {
        const int64_t n = t.at(cond).at(out).get<int64_t>();
        episodes += n;
        if (std::string(cond) == "disturbed") disturbed += n;
      }
    ahead += t.at("obstacles_ahead").get<int64_t>();
    passed += t.at("obstacles_passed").get<int64_t>();
  }
  EXPECT_EQ(episodes, l->stats().rounds * c.num_envs);
  EXPECT_GT(disturbed, 0);
  EXPECT_GT(early, 0);  // starts are uniform over demo steps: about a quarter start in the first quarter
  EXPECT_LT(early, episodes);
  EXPECT_GE(ahead, disturbed);  // obstacles are placed ahead of the start only
  EXPECT_LE(passed, ahead);
}

// stall_end=N: training episodes that go N steps without a new furthest demo step end there, tallied as time-outs
// and counted apart; episodes are shorter, so the same env steps make more of them; a resumed run equals an
// uninterrupted one, tallies included.
TEST(DdtLearner, StallEndEndsStalledTrainingEpisodesAndResumes) {
  Fixture f;
  DdtConfig c = tiny(400);
  c.eval_every_rounds = 1;
  c.eval_demos = 1;
  // Sums of one count over a run's curve points: f(the point's training tally).
  const auto sum = [](const std::string& path, const std::function<int64_t(const json&)>& f) {
    int64_t n = 0;
    for (const json& p : curve_points(path)) n += f(p.at("train"));
    return n;
  };
  const auto stall_ends = [](const json& t) { return t.value("stall_ends", int64_t{-1}); };
  const auto timeouts = [](const json& t) {
    return t.at("undisturbed").at("timeout").get<int64_t>() + t.at("disturbed").at("timeout").get<int64_t>();
  };
  auto plain = f.learner(c);
  plain->train(f.ctx(5, tmp("stall-plain")));
  EXPECT_LT(sum(tmp_path("stall-plain"), stall_ends), 0) << "logged without the option";

  c.stall_end = 4;
  const std::string whole = tmp("stall-whole"), ckpt = tmp("stall-resumed");
  auto straight = f.learner(c);
  straight->train(f.ctx(5, whole));
  const int64_t ends = sum(whole, stall_ends);
  EXPECT_GT(ends, 0);
  EXPECT_LE(ends, sum(whole, timeouts));
  EXPECT_EQ(sum(whole, tallied_episodes), straight->stats().rounds * c.num_envs);
  EXPECT_GT(straight->stats().rounds, plain->stats().rounds);

  EXPECT_EQ(params_hash(f.resumed(c, ckpt)->actor()), params_hash(straight->actor()));
  EXPECT_EQ(sum(ckpt, stall_ends), ends);
}

// mean_rollouts=1: every training episode acts with the mean action and is tallied apart ("train_mean"); a run
// stopped and resumed ends with the same weights and tallies every episode once.
TEST(DdtLearner, MeanRolloutsAreTalliedApartAndResume) {
  Fixture f("single-map/obstacles/coords:obstacle_probability=0.5");
  DdtConfig c = tiny(400);
  c.mean_rollouts = 1;
  c.eval_every_rounds = 2;
  c.eval_demos = 1;
  const auto tallies = [](const std::string& path) {
    std::pair<int64_t, int64_t> sampled_mean{0, 0};
    for (const json& p : curve_points(path)) {
      sampled_mean.first += tallied_episodes(p.at("train"));
      sampled_mean.second += tallied_episodes(p.at("train_mean"));
    }
    return sampled_mean;
  };
  const std::string whole = tmp("mean-rollouts-whole"), ckpt = tmp("mean-rollouts");
  auto straight = f.learner(c);
  straight->train(f.ctx(5, whole));
  const auto [sampled, mean] = tallies(whole);
  EXPECT_EQ(sampled, 0);
  EXPECT_EQ(mean, straight->stats().rounds * c.num_envs);

  auto resumed = f.resumed(c, ckpt);
  EXPECT_EQ(params_hash(resumed->actor()), params_hash(straight->actor()));
  EXPECT_EQ(tallies(ckpt).second, resumed->stats().rounds * c.num_envs);

  // Monte Carlo returns for the mean-action episodes' rows: other targets, other weights; named in the config.
  DdtConfig mc = c;
  mc.mean_rollout_n_step = 100;
  auto long_returns = f.learner(mc);
  long_returns->train(f.ctx(5, ""));
  EXPECT_NE(params_hash(long_returns->actor()), params_hash(straight->actor()));
  EXPECT_EQ(long_returns->config().value("mean_rollout_n_step", 0), 100);
  EXPECT_FALSE(straight->config().contains("mean_rollout_n_step"));
  // With dropout the mean-action episodes still act as the evaluated policy (no dropout): with the actor frozen
  // (no updates) their episodes are those of a run without dropout, outcome by outcome.
  const auto mean_tallies = [](const std::string& path) {
    std::vector<json> t;
    for (const json& p : curve_points(path)) t.push_back(p.at("train_mean"));
    return t;
  };
  DdtConfig frozen = c;
  frozen.updates_per_step = 0;
  f.learner(frozen)->train(f.ctx(5, tmp("frozen")));
  frozen.actor.dropout = frozen.critic.dropout = 0.5;
  f.learner(frozen)->train(f.ctx(5, tmp("frozen-dropout")));
  const std::vector<json> without = mean_tallies(tmp_path("frozen")), with = mean_tallies(tmp_path("frozen-dropout"));
  ASSERT_FALSE(without.empty());
  EXPECT_EQ(without, with);

  DdtLearner alone;  // without mean-action episodes it would change nothing: refused, not ignored
  EXPECT_THROW(alone.set_options({{"mean_rollout_n_step", "100"}}), InputError);
  EXPECT_NO_THROW(alone.set_options({{"mean_rollouts", "0.25"}, {"mean_rollout_n_step", "100"}}));
}

// recipe=obstacles resolves to the config its four options give one by one (so the cell id, which hashes the
// resolved config, is the same), options after it override it, recipe=obstacles-bc is it plus its three options,
// recipe=mujoco and recipe=manipulation are their rows' options, and an unknown recipe is refused.
TEST(DdtLearner, RecipeEqualsItsOptionsAndLaterOptionsOverrideIt) {
  const auto resolved = [](const std::vector<std::pair<std::string, std::string>>& options) {
    DdtLearner l;
    l.set_budget(Budget{"standard"});
    l.set_options(options);
    return l.config();
  };
  const json by_recipe = resolved({{"recipe", "obstacles"}});
  EXPECT_EQ(
      by_recipe,
      resolved({{"position_prior", "1"}, {"n_step", "5"}, {"mean_rollouts", "0.25"}, {"mean_rollout_n_step", "100"}}));
  EXPECT_NE(by_recipe, resolved({}));
  EXPECT_EQ(by_recipe["n_step"], 5);
  EXPECT_EQ(by_recipe["mean_rollout_n_step"], 100);
  EXPECT_EQ(resolved({{"recipe", "obstacles"}, {"curriculum", "1"}})["curriculum"], "failure-rate");
  const json overridden = resolved({{"recipe", "obstacles"}, {"n_step", "3"}});
  EXPECT_EQ(overridden["n_step"], 3);
  EXPECT_EQ(overridden["mean_rollouts"], 0.25);
  EXPECT_EQ(resolved({{"n_step", "3"}, {"recipe", "obstacles"}})["n_step"], 5);  // in its place, not first
  const json by_bc_recipe = resolved({{"recipe", "obstacles-bc"}});
  EXPECT_EQ(by_bc_recipe,
            resolved({{"recipe", "obstacles"}, {"end_flag", "1"}, {"bc_weight", "1"}, {"bc_rows", "nearest"}}));
  EXPECT_NE(by_bc_recipe, by_recipe);
  // The MuJoCo and desk leaderboard rows, whose committed cells name the options themselves.
  const json by_mujoco = resolved({{"recipe", "mujoco"}});
  EXPECT_EQ(by_mujoco,
            resolved({{"disturbed_episodes", "0.1"}, {"progress_bonus_at", "termination"}, {"keep", "best-val"}}));
  EXPECT_EQ(by_mujoco["keep"], "best-val");
  EXPECT_EQ(by_mujoco["disturbed_episodes"], 0.1);
  const json by_desk = resolved({{"recipe", "manipulation"}});
  EXPECT_EQ(by_desk, resolved({{"progress_bonus_at", "termination"}, {"keep", "best-val"}}));
  EXPECT_FALSE(by_desk.contains("disturbed_episodes"));
  EXPECT_NE(by_desk, resolved({}));
  DdtLearner bad;
  EXPECT_THROW(bad.set_options({{"recipe", "mazes"}}), InputError);
}

// The position prior's dims are resolved at setup from the observation space: the config a run file records (after
// setup) names the coordinates [8, 9] the obstacle models were trained with.
TEST(DdtLearner, ConfigAfterSetupNamesThePositionDims) {
  Fixture f("single-map/obstacles/coords");
  DdtLearner l;
  l.set_budget(Budget{"standard"});
  l.set_options({{"recipe", "obstacles-bc"}});
  EXPECT_EQ(l.config()["actor"]["position_prior"]["dims"], json::array());
  auto env = f.suite.make_env(f.setting, f.data);
  l.setup({env->observation_space(), env->action_space(), env->horizon()});
  EXPECT_EQ(l.config()["actor"]["position_prior"]["dims"], json::array({8, 9}));
}

// Each recipe still trains what its three-seed development-set result trained: those protocol-1 run files
// (results/development/vpam/single-map/obstacles/coords/ddt+standard+obstacles{,-bc}/) recorded the config before
// setup as these hashes, so a later change of a preset or a default that would alter a recipe's runs fails here, not
// in a 3-hour rerun. The hashes are written out rather than read from results/, which tests never read.
TEST(DdtLearner, RecipesResolveToTheConfigOfTheirCommittedRuns) {
  for (const auto& [recipe, hash] : std::vector<std::pair<std::string, std::string>>{
           {"obstacles", "cdaf346a377dcb2f"}, {"obstacles-bc", "e3cc681a2e0e47da"}}) {
    DdtLearner l;
    l.set_budget(Budget{"standard"});
    l.set_options({{"recipe", recipe}});
    EXPECT_EQ(hex64(fnv1a64(l.config().dump())), hash) << recipe;
  }
  // The MuJoCo and desk rows, quick, in their suites' domains (every cell of each row has this hash).
  for (const auto& [recipe, domain, hash] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"mujoco", "robotics", "f7413f1d4178cda2"}, {"manipulation", "manipulation", "334b5df566be2b35"}}) {
    DdtLearner l;
    l.set_domain(domain);
    l.set_budget(Budget{"quick"});
    l.set_options({{"recipe", recipe}});
    EXPECT_EQ(hex64(fnv1a64(l.config().dump())), hash) << recipe;
  }
}

// On the MuJoCo suites (domain "robotics") the rewards are the paper's robotics ones (Table 5: alpha 200) and the
// authors' Meta-World reward (R_task 200); the maze keeps its constants, and options still override.
TEST(DdtLearner, RoboticsDomainSetsTheRobotRewards) {
  const auto config = [](const std::string& learner, const std::string& domain,
                         const std::vector<std::pair<std::string, std::string>>& options) {
    auto l = LearnerRegistry::instance().create(learner);
    l->set_domain(domain);
    l->set_budget(Budget{"quick"});
    l->set_options(options);
    return l->config();
  };
  const json robot = config("ddt", "robotics", {});
  EXPECT_EQ(robot["reward"]["variant"], "authors-robot");
  EXPECT_EQ(robot["reward"]["goal"], 200.0);
  const json maze = config("ddt", "maze", {});
  EXPECT_EQ(maze["reward"]["variant"], "authors");
  EXPECT_EQ(maze, config("ddt", "", {}));  // no domain is the maze's: committed hashes stay
  EXPECT_EQ(config("ddt", "robotics", {{"reward", "paper"}})["reward"]["alpha"], 200.0);
  EXPECT_EQ(config("ddt", "maze", {{"reward", "paper"}})["reward"]["alpha"], 100.0);
  EXPECT_EQ(config("ddt", "robotics", {{"reward", "authors"}})["reward"]["variant"], "authors");
  const json dcrl = config("dcrl", "robotics", {});
  EXPECT_EQ(dcrl["reward"]["variant"], "task-authors");
  EXPECT_EQ(dcrl["reward"]["goal"], 200.0);
  EXPECT_EQ(dcrl["reward"]["death"], 0.0);
  EXPECT_EQ(config("dcrl", "maze", {})["reward"]["goal"], 100.0);
  // The desk tasks fail with the paper's -c (App. E.2).
  const json desk = config("ddt", "manipulation", {});
  EXPECT_EQ(desk["reward"]["variant"], "authors-robot");
  EXPECT_EQ(desk["reward"]["death"], -200.0);
  EXPECT_EQ(config("cbmrl", "manipulation", {})["reward"]["death"], -200.0);
}

// Options the development set rejected and no preset or recipe uses were removed; naming one is an error that
// names it, never a silent no-op.
TEST(DdtLearner, RemovedOptionsAreRefusedByName) {
  for (const char* key : {"stall_explore", "noise_correlation", "actor_probes", "disturbance_starts", "mean_action_q",
                          "actor_ema", "prefix_tasks"}) {
    DdtLearner l;
    try {
      l.set_options({{key, "1"}});
      ADD_FAILURE() << key << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("'") + key + "'"), std::string::npos) << e.what();
    }
  }
}

// A run killed between two learning-curve points resumes from a checkpoint whose outcome tallies (the point in
// progress, policy-sample and mean-action episodes) are not empty: the resumed curve equals the uninterrupted one.
TEST(DdtLearner, CheckpointBetweenCurvePointsKeepsTheTallies) {
  Fixture f("single-map/obstacles/coords:obstacle_probability=0.5");
  DdtConfig c = tiny(1500);
  c.mean_rollouts = 0.5;
  c.eval_every_rounds = 4;
  c.eval_demos = 1;
  c.checkpoint_every_s = 0;  // a checkpoint after every round
  const std::string ckpt = tmp("midpoint"), killed = tmp("midpoint-killed"), whole = tmp("midpoint-whole");
  // Keeps a copy of the first checkpoint written after a curve point and before the next whose tallies both hold
  // episodes, as a kill would leave it.
  struct CopyMidpoint : ProgressSink {
    std::string from, to;
    int64_t every = 0;  // rounds between curve points
    void training(double, const std::string&) override {
      const std::string state = from + "/state.json";
      if (fs::exists(to) || !fs::exists(state)) return;
      const json st = read_json_file(state);
      const int64_t rounds = st.at("rounds").get<int64_t>();
      if (rounds < every || rounds % every == 0 || tallied_episodes(st.at("train_outcomes")) == 0 ||
          tallied_episodes(st.at("mean_outcomes")) == 0)
        return;
      fs::copy(from, to, fs::copy_options::recursive);
      fs::copy_file(from + ".curve.jsonl", to + ".curve.jsonl");
    }
  } sink;
  sink.from = ckpt;
  sink.to = killed;
  sink.every = c.eval_every_rounds;
  TrainContext first = f.ctx(5, ckpt);
  first.progress = &sink;
  f.learner(c)->train(first);
  ASSERT_TRUE(fs::exists(killed + "/state.json")) << "no checkpoint between curve points with both tallies filled";
  const json st = read_json_file(killed + "/state.json");
  EXPECT_EQ(tallied_episodes(st.at("train_outcomes")) + tallied_episodes(st.at("mean_outcomes")),
            (st.at("rounds").get<int64_t>() % c.eval_every_rounds) * c.num_envs);  // the episodes since the last point

  auto resumed = f.learner(c);
  resumed->train(f.ctx(5, killed));
  auto straight = f.learner(c);
  straight->train(f.ctx(5, whole));
  EXPECT_EQ(params_hash(resumed->actor()), params_hash(straight->actor()));
  const auto curve = [](const std::string& path) {
    std::vector<json> points = curve_points(path);
    for (json& p : points)
      for (const char* timing : {"update_s", "act_s", "env_s"}) p.erase(timing);  // wall-clock, not state
    return points;
  };
  const json a = curve(killed), b = curve(whole);
  ASSERT_GE(b.size(), 2u);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << "curve point " << i;
}

// n-step rows worked by hand: n = 3, gamma = 0.5, rewards 1, 2, 3, 4, then the episode ends.
TEST(NStepQueue, RowsSumDiscountedRewardsAndStoreTheRemainingDiscount) {
  for (const bool terminal : {true, false}) {
    NStepQueue q(3, 0.5, 1, 1);
    struct Row {
      float obs, ret, next, term;
    };
    std::vector<Row> rows;
    const auto emit = [&](const float* o, const float*, float ret, const float* n, float term) {
      rows.push_back({*o, ret, *n, term});
    };
    const float s[5] = {0, 1, 2, 3, 4}, a = 0;
    for (int t = 0; t < 4; ++t) q.step(&s[t], &a, t + 1.0, &s[t + 1], t == 3, terminal, emit);
    ASSERT_EQ(rows.size(), 4u);
    // s0: 1 + 0.5*2 + 0.25*3, bootstrapping from s3 with gamma^3 (stored 1 - gamma^2).
    EXPECT_FLOAT_EQ(rows[0].obs, 0);
    EXPECT_FLOAT_EQ(rows[0].ret, 2.75f);
    EXPECT_FLOAT_EQ(rows[0].next, 3);
    EXPECT_FLOAT_EQ(rows[0].term, 0.75f);
    // The rest leave at the end, from s4: 2 + 1.5 + 1, 3 + 2, 4.
    const float ret[3] = {4.5f, 5.0f, 4.0f}, left[3] = {0.75f, 0.5f, 0.0f};
    for (int k = 1; k < 4; ++k) {
      EXPECT_FLOAT_EQ(rows[static_cast<size_t>(k)].obs, static_cast<float>(k));
      EXPECT_FLOAT_EQ(rows[static_cast<size_t>(k)].ret, ret[k - 1]);
      EXPECT_FLOAT_EQ(rows[static_cast<size_t>(k)].next, 4);
      EXPECT_FLOAT_EQ(rows[static_cast<size_t>(k)].term, terminal ? 1.0f : left[k - 1]);
    }
  }
  // n = 1 is the one-step transition.
  NStepQueue one(1, 0.99, 1, 1);
  int emitted = 0;
  const float s0 = 0, s1 = 1, a = 0;
  one.step(&s0, &a, 0.5, &s1, false, false, [&](const float*, const float*, float ret, const float*, float term) {
    ++emitted;
    EXPECT_FLOAT_EQ(ret, 0.5f);
    EXPECT_FLOAT_EQ(term, 0.0f);
  });
  EXPECT_EQ(emitted, 1);
}

TEST(DdtLearner, NonFiniteTrainingStopsWithAClearMessage) {
  Fixture f;
  DdtConfig c = tiny(2000);
  c.lr = 1e6;  // diverges
  c.reward.alpha = 1e30;
  try {
    f.learner(c)->train(f.ctx(1, ""));
    FAIL() << "expected divergence to be caught";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace osil::ddt

namespace osil::ddt {
namespace {

// The mean squared difference between a learner's actions and the demo's own, on the demo's states.
double demo_action_error(const Learner& l, const Demo& demo) {
  auto im = l.imitator(demo);
  double e = 0;
  float x[2];
  for (int t = 0; t < demo.length; ++t) {
    im->act(demo.state(t, 10), x);
    const float* ref = demo.action(t, 2);
    e += (x[0] - ref[0]) * (x[0] - ref[0]) + (x[1] - ref[1]) * (x[1] - ref[1]);
  }
  return e / demo.length;
}

// Trains `base` and `cloned` on one training demo (same seed) and returns their demo_action_error on it.
std::pair<double, double> cloning_errors(Fixture& f, const DdtConfig& base, const DdtConfig& cloned) {
  TrainContext ctx = f.ctx(3, "", 1);
  auto a = f.learner(base), b = f.learner(cloned);
  a->train(ctx);
  b->train(ctx);
  return {demo_action_error(*a, *ctx.seen[0]), demo_action_error(*b, *ctx.seen[0])};
}

// A short one-demo training whose batches are its demo's buffers only; `demo_share` of each its own transitions.
DdtConfig one_demo_config(double demo_share) {
  DdtConfig c = tiny(1500);
  c.demos_per_batch = 1;
  c.demo_share = demo_share;
  c.updates_per_step = 0.5;
  return c;
}

// bc_weight: the demo rows pull the mean action toward the demo's actions, on the training demos' own states. The
// same short training without it leaves the mean action further from them (the SAC loss alone moves it slowly).
TEST(DdtLearner, BehaviourCloningPullsTheMeanActionTowardTheDemoActions) {
  Fixture f;
  const DdtConfig plain = one_demo_config(0.5);  // half of each batch the demo's own transitions
  DdtConfig cloned = plain;
  cloned.bc_weight = 10;
  const auto [without, with] = cloning_errors(f, plain, cloned);
  std::printf("mean squared action error on the training demo: %.4f without, %.4f with bc_weight=10\n", without, with);
  EXPECT_LT(with, 0.75 * without);  // measured: 0.42 against 0.80
}

// bc_rows=nearest: with no demo rows in the batch (demo_share 0) the demo-row cloning has nothing to clone, and the
// rollout rows' pull toward the nearest demo step's action still brings the mean action to the demo's. Refused where
// the observation has no position.
TEST(DdtLearner, NearestRowCloningPullsTheMeanActionWithoutDemoRows) {
  Fixture f;
  DdtConfig demo_rows = one_demo_config(0);
  demo_rows.bc_weight = 10;
  DdtConfig nearest = demo_rows;
  nearest.bc_nearest_rows = true;
  const auto [without, with] = cloning_errors(f, demo_rows, nearest);
  std::printf("mean squared action error on the training demo: %.4f demo rows (none), %.4f nearest rows\n", without,
              with);
  EXPECT_LT(with, 0.75 * without);  // measured: 0.56 against 1.06
  expect_refused_without_coordinates(f, nearest);
}

// A one-demo toy: the shortest demo of the smoke map, learned from scratch in seconds.
TEST(DdtLearner, LearnsAOneDemoToyMaze) {
  Fixture f;
  const Demo* shortest = nullptr;
  for (const Demo* d : f.data.split("seen"))
    if (!shortest || d->length < shortest->length) shortest = d;
  TrainContext ctx = f.ctx(11, "");
  ctx.seen = {shortest};
  DdtConfig c = tiny(std::getenv("OSIL_TOY_STEPS") ? std::atoi(std::getenv("OSIL_TOY_STEPS")) : 4000);
  c.actor.d_model = c.critic.d_model = 32;
  c.actor.ff = c.critic.ff = 64;
  c.updates_per_step = 0.5;
  c.demos_per_batch = 1;
  c.batch = 64;
  c.num_envs = 4;
  auto l = f.learner(c);
  l->train(ctx);
  auto env = f.suite.make_env(f.setting, f.data);
  int success = 0;
  for (uint64_t e = 0; e < 20; ++e) {
    auto im = l->imitator(*shortest);
    const float* obs = env->reset({shortest, 0, 0.1, e, true});
    float a[2];
    while (true) {
      im->act(obs, a);
      const StepResult& r = env->step(a);
      obs = r.obs;
      if (r.terminated || r.truncated) {
        success += r.info.success;
        break;
      }
    }
  }
  std::printf("toy: demo length %d, %lld updates, success %d/20, critic loss %.3g, alpha %.3g\n", shortest->length,
              static_cast<long long>(l->stats().updates), success, l->stats().last_critic_loss, l->stats().alpha);
  EXPECT_GE(success, 16);
}

}  // namespace
}  // namespace osil::ddt
