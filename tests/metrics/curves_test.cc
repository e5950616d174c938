// SPDX-License-Identifier: MIT
#include "metrics/curves.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <filesystem>

#include "metrics/schema.h"
#include "metrics/table.h"
#include "suites/core/error.h"

namespace osil::metrics {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("osil-curves-" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// One curve point per (env_steps, seen, new_demo) triple.
void write_curve(const fs::path& file, const std::vector<std::array<double, 3>>& points) {
  std::string s;
  for (const auto& p : points)
    s += json{{"env_steps", p[0]}, {"updates", p[0] / 4}, {"seen_success", p[1]}, {"val_success", p[2]}}.dump() + "\n";
  fs::create_directories(file.parent_path());
  write_file_atomic(file.string(), s);
}

TEST(Curves, AveragesRunsOnTheRangeAllCoverAndKeepsEachRunsLastPoint) {
  const fs::path d = fresh_dir("average");
  const fs::path cell = d / "vpam/single-map/obstacles/coords/ddt";
  // Seed 0 covers 0..100, seed 1 covers 20..80 (still training: only its checkpoint's curve exists).
  write_curve(cell / "seed_0.curve.jsonl", {{0, 0.0, 0.0}, {100, 1.0, 0.5}});
  write_curve(cell / "seed_0.ckpt.curve.jsonl", {{0, 0.9, 0.9}});  // superseded by the finished run's curve
  write_curve(cell / "seed_1.ckpt.curve.jsonl", {{20, 0.2, 0.1}, {80, 0.8, 0.4}});
  CurveDef def;
  def.grid = 4;  // 20, 40, 60, 80
  const json c = build_curves({{"mine", d.string()}}, def);
  ASSERT_EQ(c["groups"].size(), 1u);
  const json& g = c["groups"][0];
  EXPECT_EQ(g["label"], "mine");
  EXPECT_EQ(g["cell"], "vpam/single-map/obstacles/coords/ddt");
  ASSERT_EQ(g["runs"].size(), 2u);
  EXPECT_EQ(g["runs"][0]["seed"], 0);
  EXPECT_EQ(g["runs"][1]["seed"], 1);
  EXPECT_EQ(g["runs"][0]["points"], 2);  // the run's file, not its checkpoint's one-point copy
  EXPECT_EQ(g["grid"], json::array({20.0, 40.0, 60.0, 80.0}));
  // At 40: seed 0 interpolates to 0.4, seed 1 to 0.4 -> mean 0.4. At 80: 0.8 and 0.8. New demos at 60: 0.3, 0.3.
  const auto at = [&](const char* stat, const char* m, size_t i) { return g[stat][m][i].get<double>(); };
  EXPECT_NEAR(at("mean", "seen_success", 1), 0.4, 1e-12);
  EXPECT_NEAR(at("mean", "seen_success", 3), 0.8, 1e-12);
  EXPECT_NEAR(at("mean", "val_success", 2), 0.3, 1e-12);
  // At 20: seed 0 gives 0.2 and 0.1 -> seen min = max = 0.2; new_demo 0.1 and 0.1.
  EXPECT_NEAR(at("min", "seen_success", 0), 0.2, 1e-12);
  EXPECT_NEAR(at("max", "val_success", 0), 0.1, 1e-12);
  // The last logged values, at each run's own end: (1.0 + 0.8) / 2.
  EXPECT_NEAR(g["last"]["seen_success"]["mean"].get<double>(), 0.9, 1e-12);
  EXPECT_EQ(g["last"]["val_success"]["per_run"], json::array({0.5, 0.4}));

  const json schema = read_json_file(std::string(OSIL_SOURCE_DIR_FOR_TESTS) + "/docs/schema/curves.schema.json");
  EXPECT_EQ(validate_schema(c, schema), std::vector<std::string>{});
  json broken = c;
  broken["groups"][0]["runs"][0].erase("x");
  EXPECT_EQ(validate_schema(broken, schema).size(), 1u);

  // The table reads the mean at a quarter, half, three quarters and the end of the grid.
  def.grid = 5;  // 20, 35, 50, 65, 80
  const std::string table = format_curves(build_curves({{"mine", d.string()}}, def), "text");
  EXPECT_NE(table.find("20–80"), std::string::npos) << table;
  EXPECT_NE(table.find("0.35  0.50  0.65  0.80  0.90"), std::string::npos) << table;
  for (const auto& [x, text] : std::vector<std::pair<double, std::string>>{
           {20, "20"}, {2500, "2.5k"}, {200029, "200k"}, {1.6e6, "1.6M"}, {2e6, "2M"}})
    EXPECT_EQ(compact_count(x), text);
}

TEST(Curves, GroupsByCellSmoothsTrailingAndReadsUpdates) {
  const fs::path d = fresh_dir("cells");
  write_curve(d / "a/ddt/seed_0.curve.jsonl", {{0, 0.0, 0.0}, {8, 1.0, 1.0}, {16, 0.0, 0.5}});
  write_curve(d / "b/ddt/seed_0.curve.jsonl", {{0, 0.5, 0.5}, {8, 0.5, 0.5}});
  CurveDef def;
  def.smooth = 2;
  def.x = "updates";
  def.grid = 3;
  const json c = build_curves({{"", d.string()}}, def);
  ASSERT_EQ(c["groups"].size(), 2u);
  EXPECT_EQ(c["groups"][0]["label"], d.string() + " a/ddt");  // one input with two cells: the cell is named
  EXPECT_EQ(c["groups"][1]["cell"], "b/ddt");
  // Trailing mean over 2 points: 0, 0.5, 0.5; x is updates = env_steps / 4.
  EXPECT_EQ(c["groups"][0]["runs"][0]["seen_success"], json::array({0.0, 0.5, 0.5}));
  EXPECT_EQ(c["groups"][0]["grid"], json::array({0.0, 2.0, 4.0}));
  EXPECT_EQ(c["groups"][1]["grid"], json::array({0.0, 1.0, 2.0}));
  def.shared_range = true;  // one range for both: what all their runs cover, 0..2
  const json shared = build_curves({{"", d.string()}}, def);
  EXPECT_EQ(shared["groups"][0]["grid"], json::array({0.0, 1.0, 2.0}));
  EXPECT_NEAR(shared["groups"][0]["mean"]["seen_success"][2].get<double>(), 0.5, 1e-12);
}

TEST(Curves, RefusesBadInputNamingTheFileAndLine) {
  const fs::path d = fresh_dir("bad");
  const auto refused = [&](const std::vector<CurveInput>& in, const std::string& needle, CurveDef def = {}) {
    try {
      build_curves(in, def);
      ADD_FAILURE() << "accepted: " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  refused({{"", (d / "nothing-here").string()}}, "does not exist");
  fs::create_directories(d / "empty");
  refused({{"", (d / "empty").string()}}, "no learning curves");
  fs::create_directories(d / "x");
  fs::create_directories(d / "z");
  write_file_atomic((d / "x/seed_0.curve.jsonl").string(),
                    "{\"env_steps\": 1, \"seen_success\": 0.5, "
                    "\"val_success\": 0.5}\n{not json\n");
  refused({{"", (d / "x").string()}}, "line 2 is not JSON");
  write_curve(d / "y/seed_0.curve.jsonl", {{10, 0.1, 0.1}, {5, 0.2, 0.2}});
  refused({{"", (d / "y").string()}}, "decreases");
  CurveDef other;
  other.metrics = {"nosuch_success"};
  refused({{"", (d / "y").string()}}, "has no number 'nosuch_success'", other);
  CurveDef bad_x;
  bad_x.x = "wall_s";
  refused({{"", (d / "y").string()}}, "must be env_steps or updates", bad_x);
  write_file_atomic((d / "z/seed_0.curve.jsonl").string(), "\n");
  refused({{"", (d / "z").string()}}, "holds no curve points");
}

}  // namespace
}  // namespace osil::metrics
