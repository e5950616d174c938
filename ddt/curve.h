// SPDX-License-Identifier: MIT
// The learning curve of a kit learner: deterministic success of the actor on a few seen and validation demos, on
// fixed episode seeds. Never a test demo: the curve is what a user watches and stops on.
#pragma once

#include <string>

#include "benchmark/learner.h"
#include "ddt/networks.h"

namespace osil::ddt {

struct CurveScores {
  double seen_success = 0, val_success = 0;
};

/// Success of `actor` on the first `n` seen and val demos of `ctx`, each one episode with the setting's own start
/// noise and disturbances (seeds derived from ctx.seed: the same episodes at every point).
CurveScores curve_success(const TrainContext& ctx, const Actor& actor, int n, bool sample);

/// Writes the curve (one JSON object per line) to `<checkpoint_dir>.curve.jsonl`, atomically; nothing without a
/// checkpoint folder. The runner keeps the finished run's copy beside its run file.
void write_curve_file(const std::string& checkpoint_dir, const json& curve);

}  // namespace osil::ddt
