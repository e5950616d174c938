// SPDX-License-Identifier: MIT
#include "benchmark/runner.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "metrics/leaderboard.h"
#include "metrics/schema.h"
#include "suites/core/error.h"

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

TEST(Runner, EpisodesPerDemoMeetsTheMinimum) {
  EXPECT_EQ(episodes_per_demo(20, 300), 15);
  EXPECT_EQ(episodes_per_demo(174, 300), 2);
  EXPECT_EQ(episodes_per_demo(2160, 300), 1);
  EXPECT_EQ(episodes_per_demo(0, 300), 0);
}

}  // namespace
}  // namespace osil
