// SPDX-License-Identifier: MIT
#include "benchmark/campaign.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "suites/core/error.h"
#include "suites/core/io.h"

namespace osil {
namespace {

namespace fs = std::filesystem;

std::string fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("osil-campaign-" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

RunRequest replay_request(const std::string& out, int seeds) {
  RunRequest r;
  r.settings = {"single-map/no-obstacles/coords", "single-map/obstacles/coords"};
  r.learner = "replay";
  r.seeds = seeds;
  r.budget = "smoke";
  r.out_dir = out;
  return r;
}

fs::file_time_type mtime(const std::string& p) { return fs::last_write_time(p); }

std::string claim_of(const PlanCell& c) { return c.cell.path.substr(0, c.cell.path.size() - 5) + ".claim"; }

// A pid that no process has: a child that has exited and been reaped.
long dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  return child;
}

std::string host() {
  char h[256] = {0};
  ::gethostname(h, sizeof h - 1);
  return h;
}

TEST(Campaign, PlanFileGathersCellsOfSeveralLearnersAndReplacesSamePaths) {
  const std::string dir = fresh_dir("write");
  const std::string out = dir + "/res", plan_path = dir + "/res/plans/p.plan.json";
  add_to_plan_file(plan_path, replay_request(out, 2), "a test campaign");
  RunRequest match = replay_request(out, 1);
  match.learner = "match";
  add_to_plan_file(plan_path, match, "");
  add_to_plan_file(plan_path, replay_request(out, 2), "");  // the same cells again: replaced, not added
  const PlanFile pf = read_plan_file(plan_path);
  EXPECT_EQ(pf.description, "a test campaign");
  EXPECT_EQ(pf.out_dir, out);
  ASSERT_EQ(pf.cells.size(), 6u);
  EXPECT_EQ(pf.cells[4].cell.learner, "match");
  EXPECT_EQ(pf.cells[0].budget, "smoke");
  // Cells of another output folder do not belong in this plan.
  EXPECT_THROW(add_to_plan_file(plan_path, replay_request(dir + "/elsewhere", 1), ""), InputError);
}

TEST(Campaign, BadPlanFilesAreRefusedNamingTheField) {
  const std::string dir = fresh_dir("bad");
  const std::string out = dir + "/res", plan_path = dir + "/p.plan.json";
  add_to_plan_file(plan_path, replay_request(out, 1), "");
  const json good = read_json_file(plan_path);
  const auto refused = [&](json j, const std::string& needle) {
    write_json_file(plan_path, j);
    try {
      read_plan_file(plan_path);
      ADD_FAILURE() << "accepted a plan without " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  json j = good;
  j["kind"] = "osil-bench-run";
  refused(j, "kind");
  j = good;
  j["protocol_version"] = 1;
  refused(j, "protocol 1");
  j = good;
  j["cells"][0].erase("budget");
  refused(j, "'budget'");
  j = good;
  j["cells"][1]["seed"] = -3;
  refused(j, "'seed'");
  j = good;
  j["cells"][0]["path"] = "/tmp/x/seed_0.json";
  refused(j, "not under");
  j = good;
  j["cells"][0]["splits"] = json::array({"sen"});
  refused(j, "sen");
  j = good;
  j["cells"][0]["learner_options"] = json::array({"novalue"});
  refused(j, "key=value");
  // Text fields of another type are named too, not left to json's type_error.
  j = good;
  j["kind"] = json::object();
  refused(j, "kind");
  j = good;
  j["description"] = 3;
  refused(j, "'description'");
}

TEST(Campaign, RunsMissingCellsOnceAndRerunsOnlyWhatIsMissingOrOfAnotherConfiguration) {
  const std::string dir = fresh_dir("run");
  const std::string out = dir + "/res", plan_path = dir + "/p.plan.json";
  add_to_plan_file(plan_path, replay_request(out, 2), "");
  const PlanFile pf = read_plan_file(plan_path);
  for (const PlanCell& c : pf.cells) EXPECT_EQ(cell_missing_reason(c), "no run file");
  PlanRunOptions o;
  o.plan_path = plan_path;
  EXPECT_EQ(run_plan(o), 0);
  for (const PlanCell& c : pf.cells) {
    EXPECT_EQ(cell_missing_reason(c), "") << c.cell.path;
    EXPECT_FALSE(fs::exists(claim_of(c))) << "claim left behind";
  }
  EXPECT_FALSE(fs::exists(out + "/plans")) << "a campaign cell must not overwrite per-learner plan files";
  // Seed-major: both settings' seed 0 were written before any seed 1 (plan order: setting, then seed).
  for (const PlanCell& a : pf.cells)
    for (const PlanCell& b : pf.cells)
      if (a.cell.seed < b.cell.seed) {
        EXPECT_LT(mtime(a.cell.path), mtime(b.cell.path)) << a.cell.path << b.cell.path;
      }

  // A run file of another seed at a cell's path, and a failed one: both are missing, and rerun.
  const auto first = mtime(pf.cells[1].cell.path);
  json r = read_json_file(pf.cells[0].cell.path);
  r["spec"]["seed"] = 7;
  write_json_file(pf.cells[0].cell.path, r);
  EXPECT_NE(cell_missing_reason(pf.cells[0]).find("seed"), std::string::npos);
  json f = read_json_file(pf.cells[2].cell.path);
  f["status"] = "failed";
  write_json_file(pf.cells[2].cell.path, f);
  EXPECT_EQ(run_plan(o), 0);
  for (const PlanCell& c : pf.cells) EXPECT_EQ(cell_missing_reason(c), "") << c.cell.path;
  EXPECT_EQ(mtime(pf.cells[1].cell.path), first) << "a done cell was rerun";
}

// A plan of replay and match on replay_request's two settings, `seeds` seeds each.
PlanFile replay_and_match_plan(const std::string& out, const std::string& plan_path, int seeds) {
  add_to_plan_file(plan_path, replay_request(out, seeds), "");
  RunRequest match = replay_request(out, seeds);
  match.learner = "match";
  add_to_plan_file(plan_path, match, "");
  return read_plan_file(plan_path);
}

// run_plan refuses `o` with a message containing `fragment`, before any cell of `pf` runs.
void expect_refused_before_running(const PlanRunOptions& o, const PlanFile& pf, const std::string& fragment) {
  try {
    run_plan(o);
    ADD_FAILURE() << "ran a plan it should have refused (" << fragment << ")";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
  for (const PlanCell& c : pf.cells) EXPECT_FALSE(fs::exists(c.cell.path)) << c.cell.path;
}

// --plan-row runs one leaderboard row's cells and leaves the others missing; a row the plan lacks is refused,
// naming the plan's rows, before anything runs.
TEST(Campaign, APlanRowRunsOnlyThatRowsCells) {
  const std::string out = fresh_dir("plan-row");
  const PlanFile pf = replay_and_match_plan(out, out + "/plan.json", 1);
  ASSERT_EQ(pf.cells.size(), 4u);
  PlanRunOptions o;
  o.plan_path = out + "/plan.json";
  o.rows = {"nearest"};
  expect_refused_before_running(o, pf, "its rows: match@smoke, replay@smoke");
  o.rows = {"match@smoke"};
  EXPECT_EQ(run_plan(o), 0);
  for (const PlanCell& c : pf.cells)
    EXPECT_EQ(cell_missing_reason(c), c.cell.learner == "match" ? "" : "no run file") << c.cell.path;
}

TEST(Campaign, APlanSeedRunsOnlyThatSeedsCellsOfTheChosenRows) {
  const std::string out = fresh_dir("plan-seed");
  const PlanFile pf = replay_and_match_plan(out, out + "/plan.json", 2);
  ASSERT_EQ(pf.cells.size(), 8u);  // 2 learners x 2 settings x 2 seeds
  PlanRunOptions o;
  o.plan_path = out + "/plan.json";
  o.seeds = {5};
  expect_refused_before_running(o, pf, "its seeds: 0, 1");
  // Seed 1 of match only: both filters hold.
  o.seeds = {1};
  o.rows = {"match@smoke"};
  EXPECT_EQ(run_plan(o), 0);
  for (const PlanCell& c : pf.cells)
    EXPECT_EQ(cell_missing_reason(c), c.cell.learner == "match" && c.cell.seed == 1 ? "" : "no run file")
        << c.cell.path;
  // Seed 0 of every row.
  o.seeds = {0};
  o.rows.clear();
  EXPECT_EQ(run_plan(o), 0);
  for (const PlanCell& c : pf.cells)
    EXPECT_EQ(cell_missing_reason(c), c.cell.seed == 0 || c.cell.learner == "match" ? "" : "no run file")
        << c.cell.path;
}

TEST(Campaign, ALiveClaimIsRespectedAndADeadOneTakenOver) {
  const std::string dir = fresh_dir("claims");
  const std::string out = dir + "/res", plan_path = dir + "/p.plan.json";
  RunRequest req = replay_request(out, 1);
  req.settings = {"single-map/no-obstacles/coords"};
  add_to_plan_file(plan_path, req, "");
  const PlanFile pf = read_plan_file(plan_path);
  ASSERT_EQ(pf.cells.size(), 1u);
  const PlanCell& c = pf.cells[0];
  make_dirs(fs::path(c.cell.path).parent_path().string());
  PlanRunOptions o;
  o.plan_path = plan_path;
  // Held by a live process (our parent): another worker's cell.
  write_file_atomic(claim_of(c), json{{"host", host()}, {"pid", static_cast<long>(::getppid())}}.dump());
  EXPECT_EQ(run_plan(o), 0);
  EXPECT_EQ(cell_missing_reason(c), "no run file");
  // Held by a process that is gone (a killed worker): taken over and run.
  write_file_atomic(claim_of(c), json{{"host", host()}, {"pid", dead_pid()}}.dump());
  EXPECT_EQ(run_plan(o), 0);
  EXPECT_EQ(cell_missing_reason(c), "");
  EXPECT_FALSE(fs::exists(claim_of(c)));
}

TEST(Campaign, APlanWhoseConfigurationNoLongerResolvesIsRefusedBeforeRunning) {
  const std::string dir = fresh_dir("stale");
  const std::string out = dir + "/res", plan_path = dir + "/p.plan.json";
  add_to_plan_file(plan_path, replay_request(out, 1), "");
  json j = read_json_file(plan_path);
  j["cells"][1]["learner_config_hash"] = "0000000000000000";
  write_json_file(plan_path, j);
  PlanRunOptions o;
  o.plan_path = plan_path;
  try {
    run_plan(o);
    ADD_FAILURE() << "ran a plan made by other defaults";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("write a new plan"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(read_plan_file(plan_path).cells[0].cell.path)) << "nothing may run before the check";
}

}  // namespace
}  // namespace osil
