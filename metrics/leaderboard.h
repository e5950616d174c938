// SPDX-License-Identifier: MIT
// Leaderboards: run files merged over seeds into per-(setting, learner, split) scores and per-learner aggregates.
#pragma once

#include <string>
#include <vector>

#include "metrics/stats.h"
#include "suites/core/io.h"

namespace osil::metrics {

/// 2: spec.splits, protocol.splits_scored, spec.evaluation (re-scored models); version 1 files still read.
inline constexpr int kRunSchemaVersion = 2;
/// 2: val and test apart (entries' role, aggregates per role), copies, excluded older-protocol runs, seed x demo CIs.
inline constexpr int kLeaderboardSchemaVersion = 2;
/// Runs of an older protocol (no validation split) are listed as excluded, never scored.
inline constexpr int kProtocolVersion = 2;

/// The budget a run's label leaves unsaid.
inline constexpr const char* kDefaultBudget = "quick";
/// "<learner>", "<learner>+<variant>" (run --variant), and "@<budget>" after either for a budget other than quick:
/// a configuration's run folder and leaderboard row.
std::string learner_label(const std::string& learner, const std::string& variant, const std::string& budget = "");

/// Checks a run file's structure; throws InputError naming `source` and the field.
void validate_run(const json& run, const std::string& source);

struct LoadedRuns {
  std::vector<json> runs;
  std::vector<std::string> paths;
  std::vector<json> planned;  ///< Cells listed by plan.json files (of this protocol) found in the folders.
};
/// Files are read as run files; folders are searched recursively for run files (kind "osil-bench-run") and
/// plan.json files. Anything unreadable or invalid is an InputError naming the file.
LoadedRuns load_runs(const std::vector<std::string>& paths_or_dirs);

/// Throws InputError naming both files when two runs of one cell score one split differently.
json build_leaderboard(const LoadedRuns& runs, const BootstrapDef& bootstrap);

/// "text" (terminal), "md" (Markdown) or "json".
std::string format_leaderboard(const json& leaderboard, const std::string& format);

}  // namespace osil::metrics
