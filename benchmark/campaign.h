// SPDX-License-Identifier: MIT
// Campaigns: a committed plan file names every cell of a study (learner, variant, options, setting, budget, seed,
// splits); `run --plan` runs the cells that have no finished run file yet, in any number of processes, at once or
// one after another. A cell is done when its run file says status "ok" for the same learner configuration, seed,
// budget and splits: the code commit is not part of that test, so a campaign spans commits (each run file records
// its own commit). Workers claim a cell by creating `<run>/seed_<k>.claim` atomically; a
// claim whose process is gone (killed) is taken over, and the cell resumes from its training checkpoint.
#pragma once

#include <string>
#include <vector>

#include "benchmark/runner.h"

namespace osil {

/// One cell of a plan file, with what it takes to run it.
struct PlanCell {
  Cell cell;
  std::string budget;
  std::vector<std::string> learner_options;  ///< "key=value", as --learner-option.
};

/// A plan file: what it is for, the output root its paths live under, and its cells in run order.
struct PlanFile {
  std::string description;
  std::string out_dir;
  std::vector<PlanCell> cells;
};

/// Reads a plan file; throws InputError naming the file and the bad field (kind, protocol, a cell's field).
PlanFile read_plan_file(const std::string& path);

/// Adds the cells of `request` to the plan file at `path` (created when missing), replacing cells with the same
/// run-file path; keeps the file's description unless `description` is given. Returns the cells added.
std::vector<PlanCell> add_to_plan_file(const std::string& path, const RunRequest& request,
                                       const std::string& description);

/// Why a plan cell still has to run ("" when it is done: its run file is ok and matches it).
std::string cell_missing_reason(const PlanCell& cell);

struct PlanRunOptions {
  std::string plan_path;
  int shard_index = 0, shard_count = 1;  ///< Static sharding on top of claims (Slurm, MPI).
  bool progress = false;
  bool force = false;    ///< Rerun done cells and ignore other workers' claims.
  bool dry_run = false;  ///< Print the cells that would run, run none.
  /// Leaderboard rows (learner[+variant][@budget], e.g. ddt+disturbed-10) whose cells to run; empty: every row.
  /// A machine can then give one learner's row priority (a campaign's headline first) without another plan file.
  std::vector<std::string> rows;
  /// Seeds whose cells to run; empty: every seed. With `rows`, a cell must match both (seed 0 of the baselines'
  /// rows, say, so every learner has one seed on every setting before any has three).
  std::vector<int> seeds;
};

/// Runs the plan's missing cells one after another, claiming each first. Seed-major order (every cell's seed 0
/// before any seed 1, so a partial campaign has whole seeds), then setting by setting, each setting's learners in
/// plan order. Returns the number of cells that failed.
int run_plan(const PlanRunOptions& options);

}  // namespace osil
