// SPDX-License-Identifier: MIT
// Cell claims (internal to the runner and the campaign): a process about to run a cell creates
// `<run>/seed_<k>.claim` atomically, so that two processes on one output folder (two campaign workers, or two
// `run` commands) never train the same cell at once and never write its checkpoint or run file over each other.
#pragma once

#include <string>

#include "benchmark/runner.h"

namespace osil {

/// Who holds a claim, and whether that process is gone: on this host, no such pid, or one started after the claim's
/// holder (a reused pid), or the claim is from before the last boot; on another host we cannot tell,
/// unless the claim names the same scheduler task as ours (`claim_task`), whose earlier incarnation is then dead
/// (its node was lost, or the task was requeued onto another).
struct ClaimHolder {
  std::string host;
  long pid = 0;
  std::string task;
  std::string boot;  // the holder's boot id, empty in claims that predate it
  long start = -1;   // the holder's start time in clock ticks after boot (/proc/<pid>/stat), -1 if not recorded
  bool gone = false;
};

/// This machine's boot id (Linux's /proc/sys/kernel/random/boot_id), empty where there is none.
std::string boot_id();

/// When process `pid` started, in clock ticks after boot; -1 where it does not exist or cannot be read.
long process_start_ticks(long pid);

/// The scheduler task this process runs as, stable across its restarts: `OSIL_TASK_ID` if set, else Slurm's
/// `<array job>_<array task>` or job id with its step and rank, followed by `/worker <i>` in a `--jobs` child
/// (`OSIL_WORKER_INDEX`); empty outside a scheduler. A scheduler runs one incarnation of a task at a time, so a
/// requeued task (on any node) takes over the claims its killed incarnation left.
std::string claim_task();

std::string claim_path(const Cell& c);
ClaimHolder read_claim(const std::string& path);

/// Claims a cell; false (and `holder` filled) where a live process holds it. A claim whose process is gone is
/// taken over. Throws InputError where the claim cannot be written (a read-only folder).
bool try_claim(const Cell& c, ClaimHolder* holder);

/// Releases our claim on destruction (the cell finished, failed or threw); a claim taken over by another process is
/// left alone.
struct ClaimGuard {
  std::string path;
  ClaimGuard() = default;
  explicit ClaimGuard(std::string p) : path(std::move(p)) {}
  ClaimGuard(const ClaimGuard&) = delete;
  ClaimGuard& operator=(const ClaimGuard&) = delete;
  ~ClaimGuard();
};

}  // namespace osil
