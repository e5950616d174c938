// SPDX-License-Identifier: MIT
#include "metrics/leaderboard.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <map>
#include <set>

#include "metrics/schema.h"
#include "suites/core/error.h"
#include "suites/core/io.h"

namespace osil::metrics {
namespace {

json fake_run(const std::string& setting, const std::string& learner, int seed, double seen, double new_demo) {
  json m;
  for (const auto& [split, s] : {std::pair<std::string, double>{"seen", seen}, {"new_demo", new_demo}})
    m[split]["all"] = {{"episodes", 100}, {"success_rate", s}, {"death_rate", 1 - s}, {"timeout_rate", 0.0}};
  return {{"schema_version", 2},
          {"kind", "osil-bench-run"},
          {"cell_id", "x"},
          {"status", "ok"},
          {"spec", {{"suite", "vpam"}, {"setting", setting}, {"learner", learner}, {"seed", seed}}},
          {"protocol", {{"version", 2}}},
          {"metrics", m}};
}

// A run of `split` with per-episode outcomes: demo d succeeds in its episodes where ok(d, episode).
json episode_run(int seed, const std::string& split, int demos, int per_demo, const std::function<bool(int, int)>& ok) {
  json r = fake_run("a/b/c", "ddt", seed, 0, 0);
  r["metrics"] = json::object();
  json e = {{"split", json::array()}, {"demo", json::array()}, {"success", json::array()}};
  int wins = 0;
  for (int d = 0; d < demos; ++d)
    for (int k = 0; k < per_demo; ++k) {
      e["split"].push_back(split), e["demo"].push_back(d), e["success"].push_back(ok(d, k) ? 1 : 0);
      wins += ok(d, k);
    }
  const double rate = double(wins) / (demos * per_demo);
  r["metrics"][split]["all"] = {{"episodes", demos * per_demo}, {"success_rate", rate}};
  r["episodes"] = e;
  return r;
}

TEST(Leaderboard, MeanSeAndIqmOverSeeds) {
  LoadedRuns runs;
  const double seen[3] = {0.9, 0.8, 1.0};
  for (int s = 0; s < 3; ++s) {
    runs.runs.push_back(fake_run("a/b/c", "match", s, seen[s], 0.5));
    runs.paths.push_back("r" + std::to_string(s));
  }
  runs.planned.push_back({{"suite", "vpam"}, {"setting", "a/b/c"}, {"learner", "match"}, {"seed", 3}});
  BootstrapDef def;
  def.reps = 1000;
  const json lb = build_leaderboard(runs, def);
  const json* e = nullptr;
  for (const json& x : lb["entries"])
    if (x["split"] == "seen" && x["condition"] == "all") e = &x;
  ASSERT_TRUE(e);
  EXPECT_NEAR((*e)["success"]["mean"].get<double>(), 0.9, 1e-12);
  EXPECT_NEAR((*e)["success"]["se"].get<double>(), 0.1 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR((*e)["success"]["iqm"].get<double>(), 0.9, 1e-12);
  EXPECT_EQ((*e)["n_seeds"], 3);
  ASSERT_EQ(lb["missing"].size(), 1u);  // seed 3 was planned, never run
  EXPECT_EQ(lb["missing"][0]["seed"], 3);
  // The aggregate is the test splits' (new_demo) alone: seen is in neither the val nor the test aggregate.
  ASSERT_EQ(lb["aggregates"].size(), 1u);
  EXPECT_EQ(lb["aggregates"][0]["splits"], "test");
  EXPECT_NEAR(lb["aggregates"][0]["mean"].get<double>(), 0.5, 1e-12);
  const std::string text = format_leaderboard(lb, "text");
  EXPECT_NE(text.find("0.90 ± 0.06 (n=3)"), std::string::npos) << text;
  EXPECT_NE(format_leaderboard(lb, "md").find("| vpam"), std::string::npos);
  EXPECT_THROW(format_leaderboard(lb, "html5"), InputError);
  const json schema = read_json_file(std::string(OSIL_SOURCE_DIR_FOR_TESTS) + "/docs/schema/leaderboard.schema.json");
  EXPECT_EQ(validate_schema(lb, schema), std::vector<std::string>{});
}

TEST(Leaderboard, ConfigurationsOfOneLearnerAreSeparateRows) {
  // Two DDT configurations with the same seeds: two rows labelled by config hash (#), not one row and duplicates.
  LoadedRuns runs;
  for (int s = 0; s < 2; ++s)
    for (const auto& [hash, seen] : {std::pair<std::string, double>{"aaaaaa11", 0.9}, {"bbbbbb22", 0.3}}) {
      json r = fake_run("a/b/c", "ddt", s, seen, 0.5);
      r["spec"]["learner_config_hash"] = hash;
      runs.runs.push_back(r);
      runs.paths.push_back(hash + std::to_string(s));
    }
  runs.runs.push_back(fake_run("a/b/c", "match", 0, 1.0, 1.0));  // one configuration: labelled by its name
  runs.paths.push_back("m0");
  BootstrapDef def;
  def.reps = 100;
  const json lb = build_leaderboard(runs, def);
  EXPECT_TRUE(lb["copies"].empty());
  std::map<std::string, double> seen;
  for (const json& x : lb["entries"])
    if (x["split"] == "seen" && x["condition"] == "all") seen[x["learner"]] = x["success"]["mean"];
  EXPECT_EQ(seen, (std::map<std::string, double>{{"ddt#aaaaaa", 0.9}, {"ddt#bbbbbb", 0.3}, {"match", 1.0}}));
}

// Val and test splits are kept apart: in separate tables and separate aggregates.
TEST(Leaderboard, ValAndTestSplitsAreTabledAndAggregatedApart) {
  LoadedRuns runs;
  for (int s = 0; s < 2; ++s) {
    json r = fake_run("a/b/c", "match", s, 0.9, 0.4);
    r["metrics"]["val_demo"]["all"] = {{"episodes", 100}, {"success_rate", 0.7}};
    runs.runs.push_back(r);
    runs.paths.push_back("r" + std::to_string(s));
  }
  BootstrapDef def;
  def.reps = 100;
  const json lb = build_leaderboard(runs, def);
  std::map<std::string, double> by_role;
  for (const json& a : lb["aggregates"]) by_role[a["splits"]] = a["mean"];
  EXPECT_EQ(by_role, (std::map<std::string, double>{{"val", 0.7}, {"test", 0.4}}));
  for (const json& e : lb["entries"])
    EXPECT_EQ(e["role"], e["split"] == "seen" ? "train" : e["split"] == "val_demo" ? "val" : "test");
  const std::string text = format_leaderboard(lb, "text");
  const size_t val = text.find("Training and validation splits"), test = text.find("Test splits");
  ASSERT_NE(val, std::string::npos) << text;
  ASSERT_NE(test, std::string::npos) << text;
  EXPECT_LT(text.find("val_demo"), test);
  EXPECT_GT(text.find("new_demo"), test);
}

// No run is dropped: a byte-equal copy of a run counts once (listed as a copy); two different runs of one cell
// are an error naming both files; a val-only run and a test-only run of one model fill one cell together.
TEST(Leaderboard, CopiesCountOnceAndTwoDifferentRunsOfACellAreRefused) {
  BootstrapDef def;
  def.reps = 100;
  LoadedRuns copies;
  for (const char* p : {"results/a/seed_0.json", "results/b/seed_0.json"}) {
    copies.runs.push_back(fake_run("a/b/c", "match", 0, 0.9, 0.5));
    copies.paths.push_back(p);
  }
  const json lb = build_leaderboard(copies, def);
  EXPECT_EQ(lb["copies"], json::array({"results/b/seed_0.json"}));
  for (const json& e : lb["entries"]) EXPECT_EQ(e["n_seeds"], 1);

  LoadedRuns clash = copies;
  clash.runs[1] = fake_run("a/b/c", "match", 0, 0.9, 0.6);
  try {
    build_leaderboard(clash, def);
    FAIL() << "two different runs of one cell were merged";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("results/a/seed_0.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("results/b/seed_0.json"), std::string::npos) << e.what();
  }

  LoadedRuns halves;
  json val = fake_run("a/b/c", "match", 0, 0.9, 0), test = fake_run("a/b/c", "match", 0, 0, 0.5);
  val["metrics"].erase("new_demo");
  test["metrics"].erase("seen");
  halves.runs = {val, test};
  halves.paths = {"val.json", "test.json"};
  const json both = build_leaderboard(halves, def);
  std::set<std::string> splits;
  for (const json& e : both["entries"]) splits.insert(e["split"]);
  EXPECT_EQ(splits, (std::set<std::string>{"seen", "new_demo"}));
  EXPECT_TRUE(both["copies"].empty());
}

// Runs of protocol 1 (chosen on their own test splits) are listed as excluded and scored nowhere.
TEST(Leaderboard, OlderProtocolRunsAreExcluded) {
  LoadedRuns runs;
  json old = fake_run("a/b/c", "ddt", 0, 0.9, 0.9);
  old["schema_version"] = 1;
  old.erase("protocol");
  runs.runs = {old, fake_run("a/b/c", "match", 0, 0.5, 0.5)};
  runs.paths = {"old.json", "new.json"};
  BootstrapDef def;
  def.reps = 100;
  const json lb = build_leaderboard(runs, def);
  ASSERT_EQ(lb["excluded"].size(), 1u);
  EXPECT_EQ(lb["excluded"][0]["path"], "old.json");
  for (const json& e : lb["entries"]) EXPECT_EQ(e["learner"], "match");
}

// A planned cell is missing unless a run of its configuration ran: another configuration's run of the same
// learner and seed does not fill it.
// A failed run file (the runner records no protocol in one: the cell never reached its evaluation) is listed as
// failed, with its error, not as a run of an older protocol.
TEST(Leaderboard, AFailedRunIsListedAsFailed) {
  LoadedRuns runs;
  json r = fake_run("a/b/c", "ddt", 0, 0, 0);
  r.erase("protocol");
  r.erase("metrics");
  r["status"] = "failed";
  r["error"] = "cannot write checkpoint 'x': No space left on device";
  runs.runs.push_back(r);
  runs.paths.push_back("f0");
  const json lb = build_leaderboard(runs, BootstrapDef{});
  ASSERT_EQ(lb["failed"].size(), 1u);
  EXPECT_EQ(lb["failed"][0]["error"], r["error"]);
  EXPECT_EQ(lb["excluded"], json::array());
  EXPECT_NE(format_leaderboard(lb, "text").find("Failed runs: 1"), std::string::npos);
}

TEST(Leaderboard, APlannedCellOfAnotherConfigurationIsMissing) {
  LoadedRuns runs;
  json r = fake_run("a/b/c", "ddt", 0, 0.9, 0.5);
  r["spec"]["learner_config_hash"] = "after-setup";
  r["spec"]["plan_config_hash"] = "aaaa";
  runs.runs = {r};
  runs.paths = {"r.json"};
  runs.planned = {
      {{"suite", "vpam"}, {"setting", "a/b/c"}, {"learner", "ddt"}, {"seed", 0}, {"learner_config_hash", "aaaa"}},
      {{"suite", "vpam"}, {"setting", "a/b/c"}, {"learner", "ddt"}, {"seed", 0}, {"learner_config_hash", "bbbb"}}};
  BootstrapDef def;
  def.reps = 100;
  const json lb = build_leaderboard(runs, def);
  ASSERT_EQ(lb["missing"].size(), 1u);
  EXPECT_EQ(lb["missing"][0]["learner_config_hash"], "bbbb");
}

// The seed x demo interval is wider than the seeds alone say when the seeds agree but the demos do not: three
// seeds that each solve the same 10 of 20 demos have no spread over seeds, yet a 20-demo sample is uncertain.
TEST(Leaderboard, SeedDemoIntervalResamplesTheDemos) {
  LoadedRuns runs;
  for (int s = 0; s < 3; ++s) {
    runs.runs.push_back(episode_run(s, "new_demo", 20, 5, [](int d, int) { return d % 2 == 0; }));
    runs.paths.push_back("s" + std::to_string(s));
  }
  BootstrapDef def;
  def.reps = 200;
  def.seed_demo_reps = 2000;
  const json lb = build_leaderboard(runs, def);
  const json& s = lb["entries"][0]["success"];
  EXPECT_NEAR(s["mean"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(s["ci_high"].get<double>() - s["ci_low"].get<double>(), 0.0, 1e-12);  // seeds alone: no spread
  EXPECT_EQ(s["n_demos"], 20);
  // A binomial over 20 demos: a 95% range of about +-0.22.
  EXPECT_LT(s["seed_demo_ci_low"].get<double>(), 0.35);
  EXPECT_GT(s["seed_demo_ci_high"].get<double>(), 0.65);
  EXPECT_NE(format_leaderboard(lb, "text").find("0.50 ± 0.00 ["), std::string::npos);
}

TEST(Leaderboard, InvalidRunFilesAreNamed) {
  try {
    validate_run({{"kind", "osil-bench-run"}, {"schema_version", 9}}, "old.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("old.json"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("schema_version"), std::string::npos);
  }
  json r = fake_run("a", "b", 0, 1.5, 0.5);
  EXPECT_THROW(validate_run(r, "range.json"), InputError);
  EXPECT_THROW(load_runs({"/nonexistent/folder"}), InputError);
}

// A folder's plans all count; a plan file named on its own counts alone (one campaign's missing cells, not every
// plan beside it).
TEST(Leaderboard, ANamedPlanFileCountsAloneAndAFolderCountsAll) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "osil_leaderboard_plans";
  fs::remove_all(dir);
  fs::create_directories(dir / "runs");
  write_json_file((dir / "runs/seed_0.json").string(), fake_run("a/b/c", "match", 0, 0.5, 0.5));
  const auto plan = [&](const std::string& name, const std::string& suite) {
    write_json_file((dir / name).string(),
                    {{"kind", "osil-bench-plan"},
                     {"protocol_version", 2},
                     {"cells", {{{"suite", suite}, {"setting", "x"}, {"learner", "match"}, {"seed", 0}}}}});
  };
  plan("vpam.plan.json", "vpam");
  plan("mujoco.plan.json", "metaworld");
  EXPECT_EQ(load_runs({(dir / "runs").string(), dir.string()}).planned.size(), 2u);
  const LoadedRuns one = load_runs({(dir / "runs").string(), (dir / "vpam.plan.json").string()});
  ASSERT_EQ(one.planned.size(), 1u);
  EXPECT_EQ(one.planned[0]["suite"], "vpam");
  EXPECT_EQ(one.runs.size(), 1u);
  fs::remove_all(dir);
}

TEST(Schema, ValidatorCatchesViolations) {
  const json schema = {{"type", "object"},
                       {"required", {"a"}},
                       {"properties", {{"a", {{"type", "integer"}, {"minimum", 0}}}, {"b", {{"enum", {"x", "y"}}}}}}};
  EXPECT_TRUE(validate_schema({{"a", 1}, {"b", "x"}}, schema).empty());
  EXPECT_EQ(validate_schema({{"b", "x"}}, schema).size(), 1u);
  EXPECT_EQ(validate_schema({{"a", -1}, {"b", "z"}}, schema).size(), 2u);
  EXPECT_EQ(validate_schema({{"a", 1.5}}, schema).size(), 1u);
}

}  // namespace
}  // namespace osil::metrics
