// SPDX-License-Identifier: MIT
// Paired comparison of two sets of runs (a baseline and a candidate: two learners, or two configurations of one).
// Episode seeds depend only on the run seed, the setting, the split, the demo and the episode index, so runs of the
// same (suite, setting, seed) on the same dataset play the same episodes: their difference can be measured episode
// by episode, which removes the evaluation noise that comparing two leaderboard means carries. What stays is the
// training noise between seeds, which only more seeds reduce; the interval below resamples both.
#pragma once

#include <string>

#include "metrics/leaderboard.h"
#include "metrics/stats.h"

namespace osil::metrics {

inline constexpr int kComparisonSchemaVersion = 1;

/// Pairs the runs of `baseline` and `candidate` by (suite, setting, seed) and compares their success rates per
/// split and condition (all / disturbed / undisturbed): per seed, the candidate's success minus the baseline's on the
/// same episodes, with the episodes the candidate wins (succeeds where the baseline fails) and loses; over seeds, the
/// mean difference, its paired standard error and a two-level bootstrap percentile interval (seeds resampled with
/// replacement, then each drawn seed's episode pairs). Throws InputError when a side holds two runs of one (suite,
/// setting, seed) (pass folders of one configuration each), when paired runs did not play the same episodes
/// (another dataset or protocol), or when no pair is found. Runs on one side only, or not "ok", are listed in
/// "unmatched". A run pair whose twins disagree on being disturbed (a disturbance that depends on the agent, as
/// MuJoCo's drop after a lift) enters the "all" condition only.
json compare_runs(const LoadedRuns& baseline, const LoadedRuns& candidate, const BootstrapDef& bootstrap);

/// "text" (terminal), "md" (Markdown) or "json".
std::string format_comparison(const json& comparison, const std::string& format);

}  // namespace osil::metrics
