// SPDX-License-Identifier: MIT
// Cell claims: a cell another live process holds is left to it; a claim whose process is gone is taken over.
#include "benchmark/claim.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "benchmark/provenance.h"
#include "benchmark/runner.h"
#include "suites/core/io.h"

namespace osil {
namespace {

namespace fs = std::filesystem;

std::string fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("osil-claim-" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  return d.string();
}

RunRequest two_seeds(const std::string& out) {
  RunRequest r;
  r.settings = {"single-map/no-obstacles/coords"};
  r.learner = "match";
  r.seeds = 2;
  r.budget = "smoke";
  r.out_dir = out;
  return r;
}

RunRequest three_seeds(const std::string& out) {
  RunRequest r = two_seeds(out);
  r.seeds = 3;
  return r;
}

// A process that stays alive until killed: the holder of a claim.
pid_t start_sleeper() {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::pause();
    ::_exit(0);
  }
  return pid;
}

void write_claim(const Cell& c, long pid) {
  write_file_atomic(claim_path(c), json{{"host", host_name()}, {"pid", pid}}.dump() + "\n");
}

TEST(Claim, ACellHeldByALiveProcessIsSkippedAndTakenOverWhenItIsGone) {
  const std::string out = fresh_dir("held");
  const std::vector<Cell> cells = plan(two_seeds(out));
  ASSERT_EQ(cells.size(), 2u);
  const pid_t holder = start_sleeper();
  ASSERT_GT(holder, 0);
  write_claim(cells[1], holder);
  EXPECT_EQ(run(two_seeds(out)), 0);
  EXPECT_TRUE(fs::exists(cells[0].path));
  EXPECT_FALSE(fs::exists(cells[1].path)) << "a cell another live process holds was run";
  EXPECT_TRUE(fs::exists(claim_path(cells[1]))) << "another process's claim was removed";
  EXPECT_FALSE(fs::exists(claim_path(cells[0]))) << "our claim outlived the cell";
  EXPECT_EQ(read_json_file(out + "/leaderboard.json")["missing"].size(), 1u);

  ::kill(holder, SIGKILL);
  ::waitpid(holder, nullptr, 0);
  EXPECT_EQ(run(two_seeds(out)), 0);
  EXPECT_TRUE(fs::exists(cells[1].path));
  EXPECT_FALSE(fs::exists(claim_path(cells[1])));
  EXPECT_EQ(read_json_file(out + "/leaderboard.json")["missing"], json::array());
}

TEST(Claim, AnUnreadableClaimIsTakenOver) {
  const std::string out = fresh_dir("unreadable");
  const std::vector<Cell> cells = plan(two_seeds(out));
  write_file_atomic(claim_path(cells[0]), "not json");
  EXPECT_EQ(run(two_seeds(out)), 0);
  EXPECT_TRUE(fs::exists(cells[0].path));
  EXPECT_FALSE(fs::exists(claim_path(cells[0])));
}

TEST(Claim, OurOwnClaimIsReleasedAndAnotherProcesssIsNot) {
  const std::string out = fresh_dir("guard");
  const Cell c = plan(two_seeds(out))[0];
  ClaimHolder holder;
  {
    ASSERT_TRUE(try_claim(c, &holder));
    ClaimGuard guard(claim_path(c));
    ClaimHolder other;
    EXPECT_FALSE(try_claim(c, &other));  // a live claim, ours too, is not claimed twice
    EXPECT_EQ(other.pid, static_cast<long>(::getpid()));
    EXPECT_EQ(read_claim(claim_path(c)).pid, static_cast<long>(::getpid()));
  }
  EXPECT_FALSE(fs::exists(claim_path(c)));
  const pid_t sleeper = start_sleeper();
  write_claim(c, sleeper);
  { ClaimGuard guard(claim_path(c)); }  // not ours: left alone
  EXPECT_TRUE(fs::exists(claim_path(c)));
  EXPECT_FALSE(try_claim(c, &holder));
  EXPECT_EQ(holder.pid, static_cast<long>(sleeper));
  EXPECT_FALSE(holder.gone);
  ::kill(sleeper, SIGKILL);
  ::waitpid(sleeper, nullptr, 0);
}

// A pid names another process after its holder died and the pid was reused, or after a reboot: the claim records
// the holder's boot id and start time, and a live pid that does not match them is not the holder.
TEST(Claim, AClaimWhosePidWasReusedOrThatPredatesTheBootIsTakenOver) {
  const std::string out = fresh_dir("reused");
  const RunRequest req = three_seeds(out);
  const std::vector<Cell> cells = plan(req);
  ASSERT_EQ(cells.size(), 3u);
  const pid_t sleeper = start_sleeper();
  ASSERT_GT(sleeper, 0);
  const long start = process_start_ticks(sleeper);
  ASSERT_GE(start, 0) << "no /proc/<pid>/stat to read";
  EXPECT_EQ(process_start_ticks(::getpid()), process_start_ticks(::getpid()));
  const std::string boot = boot_id();
  ASSERT_FALSE(boot.empty());
  const auto claim = [&](const Cell& c, const std::string& b, long s) {
    write_file_atomic(claim_path(c),
                      json{{"host", host_name()}, {"pid", sleeper}, {"boot", b}, {"start", s}}.dump() + "\n");
  };
  claim(cells[0], boot, start);            // the sleeper itself: held
  claim(cells[1], boot, start + 1);        // a process that started at another time had this pid: gone
  claim(cells[2], "another-boot", start);  // from before a reboot: gone
  EXPECT_FALSE(read_claim(claim_path(cells[0])).gone);
  EXPECT_TRUE(read_claim(claim_path(cells[1])).gone);
  EXPECT_TRUE(read_claim(claim_path(cells[2])).gone);
  EXPECT_EQ(run(req), 0);
  ::kill(sleeper, SIGKILL);
  ::waitpid(sleeper, nullptr, 0);
  EXPECT_FALSE(fs::exists(cells[0].path)) << "the live holder's cell was run";
  EXPECT_TRUE(fs::exists(claim_path(cells[0])));
  EXPECT_TRUE(fs::exists(cells[1].path)) << "a claim whose pid was reused was respected";
  EXPECT_TRUE(fs::exists(cells[2].path)) << "a claim from before the boot was respected";
  EXPECT_FALSE(fs::exists(claim_path(cells[1])));

  ClaimHolder holder;  // a claim we write records both, so a later reader can tell
  const Cell& c = cells[1];
  ASSERT_TRUE(try_claim(c, &holder));
  const ClaimHolder mine = read_claim(claim_path(c));
  EXPECT_EQ(mine.boot, boot);
  EXPECT_EQ(mine.start, process_start_ticks(::getpid()));
  EXPECT_FALSE(mine.gone);
  std::remove(claim_path(c).c_str());
}

// A requeued scheduler task may start on another node: the claims its killed incarnation left there name the same
// task and are taken over; another task's claim on another node, or one that names no task, is left alone.
TEST(Claim, OurTasksClaimFromAnotherNodeIsTakenOverAndNoOtherIs) {
  const std::string out = fresh_dir("task");
  const RunRequest req = three_seeds(out);
  const std::vector<Cell> cells = plan(req);
  ASSERT_EQ(cells.size(), 3u);
  ::setenv("OSIL_TASK_ID", "array-7", 1);
  ::setenv("OSIL_WORKER_INDEX", "1", 1);
  EXPECT_EQ(claim_task(), "array-7/worker 1");
  const auto claim_on_another_node = [](const Cell& c, const json& task) {
    json j{{"host", "another-node.invalid"}, {"pid", 4242}};
    if (!task.is_null()) j["task"] = task;
    write_file_atomic(claim_path(c), j.dump() + "\n");
  };
  claim_on_another_node(cells[0], "array-7/worker 1");
  claim_on_another_node(cells[1], "array-7/worker 0");
  claim_on_another_node(cells[2], nullptr);
  const int rc = run(req);
  ::unsetenv("OSIL_TASK_ID");
  ::unsetenv("OSIL_WORKER_INDEX");
  EXPECT_EQ(rc, 0);
  EXPECT_TRUE(fs::exists(cells[0].path)) << "our own task's claim from another node was not taken over";
  EXPECT_FALSE(fs::exists(claim_path(cells[0])));
  EXPECT_FALSE(fs::exists(cells[1].path)) << "another worker's claim was taken over";
  EXPECT_FALSE(fs::exists(cells[2].path)) << "a claim from another node that names no task was taken over";
  EXPECT_TRUE(fs::exists(claim_path(cells[1])));
  EXPECT_TRUE(fs::exists(claim_path(cells[2])));
  EXPECT_EQ(claim_task(), "");
}

}  // namespace
}  // namespace osil
