// SPDX-License-Identifier: MIT
// `osil-bench verify`: a fresh run verifies; a run file whose metrics, episode seeds, cell id, dataset checksum or
// episodes' demos and worlds do not follow from the rest is caught, with the file and the field named.
#include "benchmark/verify.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <functional>

#include "benchmark/runner.h"
#include "suites/core/error.h"
#include "suites/core/io.h"

namespace osil {
namespace {

namespace fs = std::filesystem;

struct SmokeRun {
  std::string dir, file;
};

// One match cell at the smoke budget (seconds).
const SmokeRun& smoke_run() {
  static const SmokeRun once = [] {
    SmokeRun r;
    r.dir = (fs::temp_directory_path() / ("osil-verify-" + std::to_string(::getpid()))).string();
    fs::remove_all(r.dir);
    RunRequest req;
    req.settings = {"single-map/obstacles/coords"};
    req.learner = "match";
    req.seeds = 1;
    req.budget = "smoke";
    req.out_dir = r.dir + "/runs";
    EXPECT_EQ(osil::run(req, nullptr), 0);
    r.file = plan(req).at(0).path;
    return r;
  }();
  return once;
}

// Copies the smoke run file into its own folder with `edit` applied, and verifies that folder.
VerifyReport verify_edited(const std::string& name, const std::function<void(json&)>& edit) {
  const std::string dir = smoke_run().dir + "/" + name;
  fs::create_directories(dir);
  json r = read_json_file(smoke_run().file);
  edit(r);
  write_json_file(dir + "/seed_0.json", r);
  VerifyOptions o;
  o.paths = {dir};
  return verify_runs(o);
}

bool mentions(const VerifyReport& r, const std::string& fragment) {
  for (const std::string& p : r.problems)
    if (p.find(fragment) != std::string::npos) return true;
  return false;
}

TEST(Verify, AFreshRunVerifies) {
  VerifyOptions o;
  o.paths = {smoke_run().dir + "/runs"};
  const VerifyReport r = verify_runs(o);
  EXPECT_EQ(r.files, 1);
  EXPECT_EQ(r.cell_ids_checked, 1);
  EXPECT_EQ(r.datasets_checked, 1);
  EXPECT_EQ(r.problems, std::vector<std::string>{});
}

TEST(Verify, CatchesMetricsTheEpisodesDoNotGive) {
  const VerifyReport r = verify_edited("metrics", [](json& j) {
    j["metrics"]["seen"]["all"]["success_rate"] = j["metrics"]["seen"]["all"]["success_rate"].get<double>() + 0.01;
  });
  EXPECT_TRUE(mentions(r, "metrics.seen.all.success_rate")) << ::testing::PrintToString(r.problems);
  // An episode flipped to success with the metrics left alone is the same lie from the other side.
  const VerifyReport flipped = verify_edited("episode", [](json& j) {
    auto& success = j["episodes"]["success"];
    for (auto& s : success)
      if (s == 0 || s == false) {
        s = 1;
        break;
      }
  });
  EXPECT_FALSE(flipped.problems.empty());
}

TEST(Verify, CatchesSeedsCellIdsAndDatasets) {
  EXPECT_TRUE(mentions(verify_edited("seed", [](json& j) { j["episodes"]["seed"][0] = 12345; }), "1 of "));
  EXPECT_TRUE(mentions(verify_edited("cell", [](json& j) { j["spec"]["seed"] = 7; }), "cell_id"));
  EXPECT_TRUE(mentions(verify_edited("dataset", [](json& j) { j["dataset"]["checksum"] = "0000000000000000"; }),
                       "dataset checksum"));
  EXPECT_TRUE(mentions(verify_edited("schema", [](json& j) { j.erase("timing"); }), "schema"));
  EXPECT_TRUE(mentions(verify_edited("status", [](json& j) { j["status"] = "failed"; }), "status"));
  // Numbers of the wrong kind are named, not converted (found by fuzz_run_file: a float episode seed of 1e29 was
  // converted to an integer, undefined behaviour).
  EXPECT_TRUE(mentions(verify_edited("float-seed", [](json& j) { j["episodes"]["seed"][0] = 1.0e29; }), "seed"));
  EXPECT_TRUE(mentions(verify_edited("float-demo", [](json& j) { j["episodes"]["demo"][0] = -3.5; }), "demo"));
  EXPECT_TRUE(
      mentions(verify_edited("float-dataset-seed", [](json& j) { j["dataset"]["seed"] = 1.0e30; }), "dataset.seed"));
  // Text fields of another type are problems of that file, not an exception out of verify (found by the hour-long
  // fuzz_run_file: a status that was an object ended the process with json's type_error).
  EXPECT_TRUE(mentions(verify_edited("object-status", [](json& j) { j["status"] = json::object(); }), "status is {}"));
  EXPECT_TRUE(mentions(verify_edited("number-cell-id", [](json& j) { j["cell_id"] = 7; }), "cell_id"));
  EXPECT_EQ(verify_edited("array-kind", [](json& j) { j["kind"] = json::array(); }).files, 0);
}

TEST(Verify, CatchesEpisodesOffTheirSplitOrWorld) {
  // The recorded world column is the demo's world (single-map: map 0 for every demo).
  const json stored = read_json_file(smoke_run().file);
  ASSERT_TRUE(stored.at("episodes").contains("world"));
  EXPECT_EQ(stored.at("episodes").at("world").at(0), 0);
  const VerifyReport world = verify_edited("world", [](json& j) { j["episodes"]["world"][0] = 3; });
  EXPECT_TRUE(mentions(world, "1 of ")) << ::testing::PrintToString(world.problems);
  EXPECT_TRUE(mentions(world, "world other than their demo's"));
  // A demo id that its split does not hold (one past the largest in the dataset).
  const VerifyReport foreign = verify_edited("foreign-demo", [](json& j) { j["episodes"]["demo"][0] = 100000; });
  EXPECT_TRUE(mentions(foreign, "does not hold in the regenerated dataset (first: demo 100000 of split "))
      << ::testing::PrintToString(foreign.problems);
  // Older files without the column verify (the column is optional).
  const VerifyReport older = verify_edited("no-world", [](json& j) { j["episodes"].erase("world"); });
  EXPECT_EQ(older.problems, std::vector<std::string>{});
}

TEST(Verify, IgnoresOtherFilesAndRejectsMissingPaths) {
  const std::string dir = smoke_run().dir + "/other";
  fs::create_directories(dir);
  write_json_file(dir + "/seed_0.json", json{{"kind", "osil-bench-plan"}});
  VerifyOptions o;
  o.paths = {dir};
  EXPECT_EQ(verify_runs(o).files, 0);
  o.paths = {smoke_run().dir + "/nowhere"};
  EXPECT_THROW(verify_runs(o), InputError);
}

}  // namespace
}  // namespace osil
