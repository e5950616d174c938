// SPDX-License-Identifier: MIT
#include "metrics/leaderboard.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "metrics/schema.h"
#include "suites/core/error.h"

namespace osil::metrics {
namespace {

json fake_run(const std::string& setting, const std::string& learner, int seed, double seen, double new_demo) {
  json m;
  for (const auto& [split, s] : {std::pair<std::string, double>{"seen", seen}, {"new_demo", new_demo}})
    m[split]["all"] = {{"episodes", 100}, {"success_rate", s}, {"death_rate", 1 - s}, {"timeout_rate", 0.0}};
  return {{"schema_version", 1},
          {"kind", "osil-bench-run"},
          {"cell_id", "x"},
          {"status", "ok"},
          {"spec", {{"suite", "vpam"}, {"setting", setting}, {"learner", learner}, {"seed", seed}}},
          {"metrics", m}};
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
  ASSERT_EQ(lb["aggregates"].size(), 1u);
  EXPECT_NEAR(lb["aggregates"][0]["mean"].get<double>(), (0.9 * 3 + 0.5 * 3) / 6, 1e-12);
  const std::string text = format_leaderboard(lb, "text");
  EXPECT_NE(text.find("0.90 ± 0.06 (n=3)"), std::string::npos) << text;
  EXPECT_NE(format_leaderboard(lb, "md").find("| vpam"), std::string::npos);
  EXPECT_THROW(format_leaderboard(lb, "html5"), InputError);
  const json schema = read_json_file(std::string(OSIL_SOURCE_DIR_FOR_TESTS) + "/docs/schema/leaderboard.schema.json");
  EXPECT_EQ(validate_schema(lb, schema), std::vector<std::string>{});
}

TEST(Leaderboard, ConfigurationsOfOneLearnerAreSeparateRows) {
  // Two DDT configurations with the same seeds: two rows labelled by config hash, not one row and duplicates.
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
  EXPECT_TRUE(lb["duplicates"].empty());
  std::map<std::string, double> seen;
  for (const json& x : lb["entries"])
    if (x["split"] == "seen" && x["condition"] == "all") seen[x["learner"]] = x["success"]["mean"];
  EXPECT_EQ(seen, (std::map<std::string, double>{{"ddt@aaaaaa", 0.9}, {"ddt@bbbbbb", 0.3}, {"match", 1.0}}));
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
