// SPDX-License-Identifier: MIT
#include "benchmark/runner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "metrics/leaderboard.h"
#include "metrics/schema.h"
#include "metrics/scores.h"
#include "suites/core/error.h"
#include "suites/vpam/vpam_suite.h"

namespace osil {
namespace {

namespace fs = std::filesystem;

std::string fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("osil-runner-" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  return d.string();
}

RunRequest smoke_request(const std::string& out) {
  RunRequest r;
  r.settings = {"single-map/obstacles/coords"};
  r.learner = "match";
  r.seeds = 2;
  r.budget = "smoke";
  r.out_dir = out;
  return r;
}

TEST(Runner, WritesValidRunFilesAndALeaderboard) {
  const std::string out = fresh_dir("basic");
  std::string table;
  EXPECT_EQ(run(smoke_request(out), &table), 0);
  const auto cells = plan(smoke_request(out));
  ASSERT_EQ(cells.size(), 2u);
  const json schema = read_json_file(std::string(OSIL_SOURCE_DIR_FOR_TESTS) + "/docs/schema/run.schema.json");
  for (const Cell& c : cells) {
    ASSERT_TRUE(fs::exists(c.path)) << c.path;
    const json r = read_json_file(c.path);
    EXPECT_EQ(metrics::validate_schema(r, schema), std::vector<std::string>{}) << c.path;
    EXPECT_EQ(r["status"], "ok");
    EXPECT_EQ(r["cell_id"], c.cell_id);
    // Enough episodes per split for the smoke budget's minimum.
    EXPECT_GE(r["metrics"]["seen"]["all"]["episodes"].get<int>(), 20);
    EXPECT_GE(r["metrics"]["new_demo"]["all"]["episodes"].get<int>(), 20);
  }
  EXPECT_TRUE(fs::exists(out + "/leaderboard.json"));
  EXPECT_NE(table.find("single-map/obstacles/coords"), std::string::npos);
  // The plan the run writes beside its results names the budget: every cell it ran is found, none listed missing.
  EXPECT_EQ(read_json_file(out + "/leaderboard.json")["missing"], json::array());
  EXPECT_EQ(table.find("Missing cells"), std::string::npos) << table;
}

// A shard with no cells of its own (more shards than cells) succeeds without waiting for, or tabulating, the others:
// it used to fail building a leaderboard before the other shard had written its run file.
TEST(Runner, AShardWithoutCellsSucceedsBeforeTheOthersWrite) {
  const std::string out = fresh_dir("empty-shard");
  RunRequest r = smoke_request(out);
  r.seeds = 1;
  r.shard_index = 1;
  r.shard_count = 2;
  std::string table = "stale";
  EXPECT_EQ(run(r, &table), 0);
  EXPECT_EQ(table, "");
  EXPECT_FALSE(fs::exists(out + "/leaderboard.json"));
  r.shard_index = 0;  // the shard that has the cell runs it and writes the leaderboard
  EXPECT_EQ(run(r, &table), 0);
  EXPECT_TRUE(fs::exists(plan(r)[0].path));
  EXPECT_TRUE(fs::exists(out + "/leaderboard.json"));
}

TEST(Runner, FinishedCellsAreSkippedOnARerun) {
  const std::string out = fresh_dir("resume");
  ASSERT_EQ(run(smoke_request(out)), 0);
  const auto cells = plan(smoke_request(out));
  const auto before = fs::last_write_time(cells[0].path);
  const std::string bytes = read_file(cells[1].path);
  fs::remove(cells[1].path);  // as if the run had been killed before seed 1 finished
  ASSERT_EQ(run(smoke_request(out)), 0);
  EXPECT_EQ(fs::last_write_time(cells[0].path), before);  // not rerun
  ASSERT_TRUE(fs::exists(cells[1].path));
  // The rerun cell reproduces the same metrics and episodes (everything but timing and provenance).
  json a = json::parse(bytes), b = read_json_file(cells[1].path);
  EXPECT_EQ(a["metrics"], b["metrics"]);
  EXPECT_EQ(a["episodes"], b["episodes"]);
  // A foreign JSON file at a cell's path (an array, or fields of other types) is not a finished cell: it is run again.
  write_file_atomic(cells[0].path, "[]");
  write_file_atomic(cells[1].path, R"({"cell_id": 3, "status": {}})");
  ASSERT_EQ(run(smoke_request(out)), 0);
  EXPECT_EQ(read_json_file(cells[0].path)["status"], "ok");
  EXPECT_EQ(read_json_file(cells[1].path)["episodes"], a["episodes"]);
}

TEST(Runner, EpisodeSeedsAreSharedAcrossLearners) {
  const std::string out = fresh_dir("crn");
  RunRequest m = smoke_request(out), r = smoke_request(out);
  r.learner = "replay";
  ASSERT_EQ(run(m), 0);
  ASSERT_EQ(run(r), 0);
  const json a = read_json_file(plan(m)[0].path), b = read_json_file(plan(r)[0].path);
  EXPECT_EQ(a["episodes"]["seed"], b["episodes"]["seed"]);
  EXPECT_EQ(a["episodes"]["disturbances"], b["episodes"]["disturbances"]);  // the same obstacles for both
  // Seeds differ between run seeds.
  const json a1 = read_json_file(plan(m)[1].path);
  EXPECT_NE(a["episodes"]["seed"], a1["episodes"]["seed"]);
}

TEST(Runner, BadRequestsFailBeforeWriting) {
  const std::string out = fresh_dir("bad");
  RunRequest r = smoke_request(out);
  r.learner = "nope";
  EXPECT_THROW(run(r), InputError);
  r = smoke_request(out);
  r.settings = {"single-map/obstacles/coords", "x/y/z"};
  EXPECT_THROW(run(r), InputError);
  r = smoke_request(out);
  r.budget = "huge";
  EXPECT_THROW(run(r), InputError);
  EXPECT_FALSE(fs::exists(out));
}

// A named variant is a folder and a leaderboard row of its own beside the learner's defaults (and so is a budget); a
// name that is not a
// plain folder name is refused before anything is written.
TEST(Runner, AVariantIsItsOwnFolderAndLeaderboardRow) {
  const std::string out = fresh_dir("variant");
  RunRequest base = smoke_request(out);
  base.seeds = 1;
  RunRequest named = base;
  named.variant = "ray-length=1.5";
  ASSERT_EQ(run(base), 0);
  ASSERT_EQ(run(named), 0);
  const Cell cell = plan(named).front();
  // A budget other than quick is part of the name too: a smoke run never sits in a quick run's folder or row.
  EXPECT_EQ(fs::path(cell.path).parent_path().filename(), "match+ray-length=1.5@smoke");
  EXPECT_EQ(read_json_file(cell.path)["spec"]["variant"], "ray-length=1.5");
  EXPECT_FALSE(read_json_file(plan(base).front().path)["spec"].contains("variant"));
  const json lb = metrics::build_leaderboard(metrics::load_runs({out}), {});
  std::set<std::string> rows;
  for (const json& e : lb["entries"]) rows.insert(e["learner"].get<std::string>());
  EXPECT_EQ(rows, (std::set<std::string>{"match@smoke", "match+ray-length=1.5@smoke"}));
  for (const std::string& bad : std::vector<std::string>{"a/b", "..", "x y", std::string(65, 'v')}) {
    RunRequest r = smoke_request(fresh_dir("variant-bad"));
    r.variant = bad;
    EXPECT_THROW(run(r), InputError) << bad;
    EXPECT_FALSE(fs::exists(r.out_dir)) << bad;
  }
}

// A learner that records what its training context shows it, and whose config is resolved at setup (as DDT's
// position prior is).
struct ContextProbe : Learner {
  static inline std::vector<Demo> reached;  // copies of every demo the context showed
  static inline size_t val_demo = 0, val_map = 0;
  json config() const override { return {{"obs_dims", resolved_}}; }
  void setup(const TaskSpaces& spaces) override {
    Learner::setup(spaces);
    resolved_ = static_cast<int>(spaces.observation.dim());
  }
  void train(const TrainContext& ctx) override {
    reached.clear();
    for (const auto* split : {&ctx.seen, &ctx.val_demo, &ctx.val_map})
      for (const Demo* d : *split) reached.push_back(*d);
    val_demo = ctx.val_demo.size(), val_map = ctx.val_map.size();
    ctx.make_env()->reset({ctx.seen.front(), 0, -1, 1});  // the env factory works on the view's demos
  }
  std::unique_ptr<Imitator> imitator(const Demo& demo) const override {
    struct Still : Imitator {
      void act(const float*, float* a) override { a[0] = a[1] = 0; }
    };
    return std::make_unique<Still>();
  }
  int resolved_ = 0;
};
OSIL_REGISTER_LEARNER(ContextProbe, "test-context-probe", "tests: records its training context");

// Through its context a learner reaches the training and val demos, and no demo of a test split: neither by id nor
// by content. The run file records the config as resolved at setup, not before it.
TEST(Runner, ALearnerCannotReachATestDemoThroughItsContext) {
  const std::string out = fresh_dir("sealed");
  RunRequest r = smoke_request(out);
  r.settings = {"multi-map/obstacles/coords"};
  r.learner = "test-context-probe";
  r.seeds = 1;
  ASSERT_EQ(run(r), 0);
  const Dataset d = vpam::VpamSuite().generate_dataset("multi-map/obstacles/coords", 0, "smoke");
  ASSERT_FALSE(d.split("new_demo").empty());
  ASSERT_FALSE(d.split("new_map").empty());
  std::set<int> allowed;
  for (const char* split : {"seen", "val_demo", "val_map"})
    for (const Demo* demo : d.split(split)) allowed.insert(demo->id);
  ASSERT_EQ(ContextProbe::reached.size(), allowed.size());
  EXPECT_EQ(ContextProbe::val_demo, d.split("val_demo").size());
  EXPECT_EQ(ContextProbe::val_map, d.split("val_map").size());
  for (const Demo& seen : ContextProbe::reached) {
    EXPECT_TRUE(allowed.count(seen.id)) << seen.id;
    for (const char* split : {"new_demo", "new_map"})
      for (const Demo* test : d.split(split))
        EXPECT_FALSE(seen.variant.world == test->variant.world && seen.variant.params == test->variant.params &&
                     seen.states == test->states)
            << split << " demo " << test->id;
  }
  const json run_file = read_json_file(plan(r)[0].path);
  EXPECT_EQ(run_file["spec"]["learner_config"], (json{{"obs_dims", 10}}));  // after setup
  EXPECT_EQ(
      run_file["protocol"]["splits_scored"],
      (json{{"seen", "train"}, {"val_demo", "val"}, {"val_map", "val"}, {"new_demo", "test"}, {"new_map", "test"}}));
}

// Screening on val, then scoring the same model on the test splits, gives what one run of all splits gives: the
// same episodes and scores per split; the re-scored run records the model's training config, not the command
// line's, and its evaluation options beside it. (Training is deterministic in the seed, DdtLearner's golden-hash
// test, so the model is scored here once more on all splits rather than trained twice.)
TEST(Runner, AValScreenThenItsModelsTestSplitsEqualsOneRunOfAll) {
  const std::string out = fresh_dir("val-then-test");
  RunRequest all = smoke_request(out + "/all");
  all.learner = "ddt";
  all.seeds = 1;
  all.settings = {"single-map/no-obstacles/coords"};
  RunRequest val = all, test = all;
  val.out_dir = out + "/val";
  val.splits = "val";
  test.out_dir = out + "/test";
  test.splits = "test";
  test.learner_options = {{"eval_policy", "mean"}};
  ASSERT_EQ(run(val), 0);
  const std::string trained = plan(val)[0].path;
  test.model_dir = all.model_dir = trained.substr(0, trained.size() - 5) + ".model";
  ASSERT_EQ(run(all), 0);
  ASSERT_EQ(run(test), 0);
  const json a = read_json_file(plan(all)[0].path), v = read_json_file(trained), t = read_json_file(plan(test)[0].path);
  EXPECT_EQ(v["spec"]["splits"], (json{"seen", "val_demo", "val_map"}));  // as asked; the single map has no val_map
  EXPECT_EQ(v["protocol"]["splits_scored"], (json{{"seen", "train"}, {"val_demo", "val"}}));
  EXPECT_EQ(t["protocol"]["splits_scored"], (json{{"new_demo", "test"}}));
  EXPECT_EQ(v["metrics"]["seen"], a["metrics"]["seen"]);
  EXPECT_EQ(v["metrics"]["val_demo"], a["metrics"]["val_demo"]);
  EXPECT_EQ(t["metrics"]["new_demo"], a["metrics"]["new_demo"]);
  EXPECT_FALSE(v["metrics"].contains("new_demo"));
  EXPECT_EQ(t["metrics"].size(), 1u);
  EXPECT_EQ(t["spec"]["learner_config"], v["spec"]["learner_config"]);
  EXPECT_EQ(t["spec"]["learner_config_hash"], v["spec"]["learner_config_hash"]);
  EXPECT_EQ(t["spec"]["evaluation"]["learner_options"], (json{"eval_policy=mean"}));
  // The two halves fill one leaderboard cell, as the one run of all splits does.
  metrics::LoadedRuns halves = metrics::load_runs({trained, plan(test)[0].path});
  const json lb = metrics::build_leaderboard(halves, metrics::BootstrapDef{100});
  std::set<std::string> splits;
  for (const json& e : lb["entries"]) splits.insert(e["split"]);
  EXPECT_EQ(splits, (std::set<std::string>{"seen", "val_demo", "new_demo"}));
}

TEST(Runner, SplitsAreParsedOrRefused) {
  EXPECT_EQ(parse_splits("val"), (std::vector<std::string>{"seen", "val_demo", "val_map"}));
  EXPECT_EQ(parse_splits("test"), (std::vector<std::string>{"new_demo", "new_map"}));
  EXPECT_EQ(parse_splits("all"), split_names());
  EXPECT_EQ(parse_splits("new_demo,seen"), (std::vector<std::string>{"seen", "new_demo"}));
  EXPECT_THROW(parse_splits("validation"), InputError);
  EXPECT_THROW(parse_splits("seen,"), InputError);
}

TEST(Runner, EpisodesPerDemoMeetsTheMinimum) {
  EXPECT_EQ(episodes_per_demo(20, 300), 15);
  EXPECT_EQ(episodes_per_demo(174, 300), 2);
  EXPECT_EQ(episodes_per_demo(2160, 300), 1);
  EXPECT_EQ(episodes_per_demo(0, 300), 0);
}

// A MuJoCo disturbance happens during the episode (the drop once the object is lifted): the episode counts as
// disturbed, as a VPAM episode with an obstacle placed at reset does.
TEST(Runner, RecordsDisturbancesThatHappenDuringTheEpisode) {
  const std::string out = fresh_dir("mujoco-disturbed");
  RunRequest r;
  r.suite = "metaworld";
  r.settings = {"shelf-place/disturbance"};
  r.learner = "replay";
  r.seeds = 1;
  r.budget = "smoke";
  r.out_dir = out;
  ASSERT_EQ(run(r, nullptr), 0);
  const json j = read_json_file(plan(r).at(0).path);
  const json& seen = j["metrics"]["seen"];
  ASSERT_TRUE(seen.contains("disturbed")) << seen.dump();
  EXPECT_EQ(seen["disturbed"]["episodes"], seen["all"]["episodes"]);  // replay lifts the box every time
  EXPECT_EQ(seen["disturbed"]["success_rate"], 0.0);                  // and cannot grasp it again
}

// Each episode records its demo's world (VPAM's map here), so a per-map or per-task breakdown needs no dataset.
TEST(Runner, RecordsEachEpisodesWorld) {
  const std::string out = fresh_dir("worlds");
  RunRequest r = smoke_request(out);
  r.settings = {"multi-map/no-obstacles/coords"};
  r.seeds = 1;
  ASSERT_EQ(run(r, nullptr), 0);
  const json j = read_json_file(plan(r).at(0).path);
  const json& eps = j["episodes"];
  ASSERT_TRUE(eps.contains("world"));
  ASSERT_EQ(eps["world"].size(), eps["demo"].size());
  const Dataset d = vpam::VpamSuite().generate_dataset("multi-map/no-obstacles/coords", 0, "smoke");
  std::set<int> seen_worlds, new_map_worlds;
  for (size_t i = 0; i < eps["demo"].size(); ++i) {
    const int demo = eps["demo"][i].get<int>(), world = eps["world"][i].get<int>();
    EXPECT_EQ(world, d.demos.at(static_cast<size_t>(demo)).variant.world) << "episode row " << i;
    if (eps["split"][i] == "seen") seen_worlds.insert(world);
    if (eps["split"][i] == "new_map") new_map_worlds.insert(world);
  }
  EXPECT_GT(seen_worlds.size(), 1u);
  for (int w : new_map_worlds) EXPECT_EQ(seen_worlds.count(w), 0u) << "new_map's map " << w << " was trained on";
  // The column round-trips; a table without it (older files) reads as unknown; a bad one is refused.
  const std::vector<metrics::EpisodeRecord> back = metrics::episodes_from_json(eps);
  EXPECT_EQ(metrics::episodes_to_json(back), eps);
  json old = eps;
  old.erase("world");
  EXPECT_EQ(metrics::episodes_from_json(old).at(0).world, -1);
  EXPECT_FALSE(metrics::episodes_to_json(metrics::episodes_from_json(old)).contains("world"));
  json bad = eps;
  bad["world"][0] = -2;
  EXPECT_THROW(metrics::episodes_from_json(bad), InputError);
  bad["world"] = json::array({0});
  EXPECT_THROW(metrics::episodes_from_json(bad), InputError);
}

}  // namespace
}  // namespace osil
