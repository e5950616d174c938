// SPDX-License-Identifier: MIT
#include "metrics/compare.h"

#include <gtest/gtest.h>

#include <cmath>

#include "metrics/schema.h"
#include "metrics/scores.h"
#include "suites/core/error.h"

namespace osil::metrics {
namespace {

// A run whose "seen" split has one episode per entry of `success`; episode i is disturbed when disturbed[i].
json run_with(const std::string& learner, uint64_t seed, const std::vector<int>& success,
              const std::vector<int>& disturbed, const std::string& hash = "") {
  std::vector<EpisodeRecord> eps;
  for (size_t i = 0; i < success.size(); ++i) {
    EpisodeRecord e;
    e.split = "seen";
    e.demo = static_cast<int>(i);
    e.episode = 0;
    e.seed = 1000 * seed + i;  // as derive_seed would: a function of the run seed and the episode
    e.success = success[i] != 0;
    e.death = !e.success;
    e.disturbances = disturbed[i];
    eps.push_back(e);
  }
  json spec = {{"suite", "vpam"}, {"setting", "a/b/c"}, {"learner", learner}, {"seed", seed}};
  if (!hash.empty()) spec["learner_config_hash"] = hash;
  return {{"schema_version", 1},
          {"kind", "osil-bench-run"},
          {"cell_id", "x"},
          {"status", "ok"},
          {"spec", spec},
          {"metrics", summarize(eps)},
          {"episodes", episodes_to_json(eps)}};
}

LoadedRuns runs_of(std::vector<json> runs) {
  LoadedRuns out;
  for (size_t i = 0; i < runs.size(); ++i) out.paths.push_back("r" + std::to_string(i) + ".json");
  out.runs = std::move(runs);
  return out;
}

const json& entry(const json& c, const std::string& cond) {
  for (const json& e : c["entries"])
    if (e["split"] == "seen" && e["condition"] == cond) return e;
  throw std::runtime_error("no entry " + cond);
}

TEST(Compare, PairsEpisodesBySeedAndCountsWinsAndLosses) {
  const std::vector<int> dist = {0, 0, 1, 1};
  // Seed 0: baseline 1100, candidate 1110 (+1 win, disturbed). Seed 1: baseline 1011, candidate 0111 (one win, one
  // loss, both undisturbed).
  const LoadedRuns a = runs_of({run_with("x", 0, {1, 1, 0, 0}, dist), run_with("x", 1, {1, 0, 1, 1}, dist)});
  const LoadedRuns b = runs_of({run_with("y", 0, {1, 1, 1, 0}, dist), run_with("y", 1, {0, 1, 1, 1}, dist)});
  BootstrapDef def;
  def.reps = 2000;
  const json c = compare_runs(a, b, def);
  EXPECT_EQ(c["pairs"], 2);
  const json& all = entry(c, "all");
  EXPECT_EQ(all["n_seeds"], 2);
  EXPECT_EQ(all["episodes"], 8);
  EXPECT_EQ(all["won"], 2);
  EXPECT_EQ(all["lost"], 1);
  EXPECT_NEAR(all["baseline"].get<double>(), (0.5 + 0.75) / 2, 1e-12);
  EXPECT_NEAR(all["candidate"].get<double>(), (0.75 + 0.75) / 2, 1e-12);
  EXPECT_NEAR(all["difference"]["mean"].get<double>(), 0.125, 1e-12);
  EXPECT_NEAR(all["difference"]["se"].get<double>(), 0.125, 1e-12);  // diffs 0.25 and 0: sd 0.177 / sqrt 2
  EXPECT_EQ(all["seeds_better"], 1);
  EXPECT_LE(all["difference"]["ci_low"].get<double>(), 0.125);
  EXPECT_GE(all["difference"]["ci_high"].get<double>(), 0.125);
  ASSERT_EQ(all["per_seed"].size(), 2u);
  EXPECT_NEAR(all["per_seed"][0]["difference"].get<double>(), 0.25, 1e-12);
  EXPECT_NEAR(all["per_seed"][1]["difference"].get<double>(), 0.0, 1e-12);
  // Conditions: the win of seed 0 is disturbed; seed 1's win and loss are undisturbed.
  EXPECT_EQ(entry(c, "disturbed")["won"], 1);
  EXPECT_EQ(entry(c, "disturbed")["lost"], 0);
  EXPECT_NEAR(entry(c, "disturbed")["difference"]["mean"].get<double>(), 0.25, 1e-12);  // 0.5 and 0
  EXPECT_EQ(entry(c, "undisturbed")["won"], 1);
  EXPECT_EQ(entry(c, "undisturbed")["lost"], 1);
  EXPECT_TRUE(c["unmatched"].empty());
  const std::string text = format_comparison(c, "text");
  EXPECT_NE(text.find("+0.125 ± 0.125"), std::string::npos) << text;
  EXPECT_NE(text.find("2 / 1 of 8"), std::string::npos) << text;
  EXPECT_NE(format_comparison(c, "md").find("| vpam"), std::string::npos);
  EXPECT_THROW(format_comparison(c, "csv"), InputError);
  const json schema = read_json_file(std::string(OSIL_SOURCE_DIR_FOR_TESTS) + "/docs/schema/comparison.schema.json");
  EXPECT_EQ(validate_schema(c, schema), std::vector<std::string>{});
  json broken = c;
  broken["entries"][0]["difference"].erase("ci_low");
  EXPECT_EQ(validate_schema(broken, schema).size(), 1u);
}

TEST(Compare, AUniformWinHasADegenerateIntervalAndTheSameSeedGivesTheSameInterval) {
  const std::vector<int> dist = {0, 0, 0};
  const LoadedRuns a = runs_of({run_with("x", 0, {0, 0, 0}, dist), run_with("x", 1, {0, 0, 0}, dist)});
  const LoadedRuns b = runs_of({run_with("y", 0, {1, 1, 1}, dist), run_with("y", 1, {1, 1, 1}, dist)});
  BootstrapDef def;
  def.reps = 500;
  const json c = compare_runs(a, b, def);
  EXPECT_DOUBLE_EQ(entry(c, "all")["difference"]["ci_low"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(entry(c, "all")["difference"]["ci_high"].get<double>(), 1.0);
  // A mixed case, twice with one bootstrap seed: the same interval.
  const LoadedRuns m = runs_of({run_with("y", 0, {1, 0, 1}, dist), run_with("y", 1, {0, 0, 1}, dist)});
  const json c1 = compare_runs(a, m, def), c2 = compare_runs(a, m, def);
  EXPECT_EQ(entry(c1, "all")["difference"], entry(c2, "all")["difference"]);
  EXPECT_LT(entry(c1, "all")["difference"]["ci_low"].get<double>(),
            entry(c1, "all")["difference"]["ci_high"].get<double>());
}

TEST(Compare, RefusesAmbiguousOrUnpairedRunsAndListsUnmatchedOnes) {
  const std::vector<int> dist = {0, 1};
  const json base = run_with("x", 0, {1, 0}, dist);
  // Two configurations of one learner for the same seed on one side: which to pair is unknown.
  try {
    compare_runs(runs_of({base, run_with("x", 0, {1, 1}, dist, "abcdef12")}), runs_of({base}), BootstrapDef{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("two runs of vpam a/b/c seed 0"), std::string::npos) << e.what();
  }
  // Other episodes (another dataset): refused, not silently paired.
  json other = run_with("y", 0, {1, 0}, dist);
  other["episodes"]["seed"][1] = 77;
  EXPECT_THROW(compare_runs(runs_of({base}), runs_of({other}), BootstrapDef{}), InputError);
  json fewer = run_with("y", 0, {1}, {0});
  EXPECT_THROW(compare_runs(runs_of({base}), runs_of({fewer}), BootstrapDef{}), InputError);
  // Twins whose disturbance differs (a MuJoCo drop fires only after a lift): compared over all episodes only, since
  // the conditions then depend on the agent.
  {
    BootstrapDef few;
    few.reps = 10;
    const json c = compare_runs(runs_of({base}), runs_of({run_with("y", 0, {1, 1}, {1, 1})}), few);
    ASSERT_EQ(c["entries"].size(), 1u);
    EXPECT_EQ(c["entries"][0]["condition"], "all");
    EXPECT_EQ(c["entries"][0]["won"], 1);
  }
  // No common (suite, setting, seed).
  EXPECT_THROW(compare_runs(runs_of({base}), runs_of({run_with("y", 1, {1, 0}, dist)}), BootstrapDef{}), InputError);
  // A seed on one side only, and a failed run, are listed, not compared.
  json failed = run_with("y", 2, {1, 0}, dist);
  failed["status"] = "failed";
  BootstrapDef def;
  def.reps = 10;
  const json c = compare_runs(runs_of({base, run_with("x", 1, {1, 0}, dist)}),
                              runs_of({run_with("y", 0, {1, 1}, dist), failed}), def);
  EXPECT_EQ(c["pairs"], 1);
  ASSERT_EQ(c["unmatched"].size(), 2u);
  EXPECT_NE(format_comparison(c, "text").find("Not compared: 2"), std::string::npos);
}

}  // namespace
}  // namespace osil::metrics
