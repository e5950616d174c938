// SPDX-License-Identifier: MIT
// Learning curves across runs: the held-out success a trainable learner logs while it trains (DDT writes one JSON
// object per point to <run>.curve.jsonl, or <run>.ckpt.curve.jsonl while its checkpoint is live), gathered per
// configuration, resampled onto a common grid and averaged over seeds. The paper's Fig. 8a (ablations) and
// Fig. 5 (training curves) are figures of this kind; `osil-bench curves` prints them as a table and draws them.
#pragma once

#include <string>
#include <vector>

#include "suites/core/io.h"

namespace osil::metrics {

inline constexpr int kCurvesSchemaVersion = 1;

/// One configuration to plot: every curve file under `path` (a folder, searched recursively, or one file).
struct CurveInput {
  std::string label;  ///< Legend name; empty: the path.
  std::string path;
};

struct CurveDef {
  std::string x = "env_steps";  ///< The x axis: "env_steps" or "updates" (counts, so machine-independent).
  /// The logged success rates to aggregate (each a key of every curve point).
  std::vector<std::string> metrics = {"seen_success", "val_success"};
  int grid = 25;   ///< Points of the common grid each group is resampled onto (>= 2).
  int smooth = 1;  ///< Trailing moving average over this many logged points per seed before resampling (1: none).
  /// false: each group's grid spans the range its own runs cover; true: the range every run of every group covers,
  /// so the table's columns sit at the same x for all configurations (`--shared-range`).
  bool shared_range = false;
  /// Only finished runs' curves (<run>.curve.jsonl), not the live checkpoints' of runs still training: what a
  /// committed results tree holds.
  bool finished_only = false;
};

/// Reads the curves of every input. Curves under one input are grouped by the folder they sit in (a run's cell:
/// suite/setting/learner), their seed read from the file name (seed_<k>...). Per group: each seed's logged points
/// (smoothed), and on a grid over the x range all seeds cover (largest first point .. smallest last point), the
/// mean, minimum and maximum over seeds of each seed's curve interpolated linearly; and each seed's last logged
/// value. Throws InputError for a path that does not exist, an input without curve files, an unreadable or
/// malformed line (named by file and line), a point without the x key or a metric, or a bad definition.
json build_curves(const std::vector<CurveInput>& inputs, const CurveDef& def);

/// "text" (terminal), "md" (Markdown): per group and metric, the seed mean at a quarter, half, three quarters and
/// the end of the common range, and the mean of the seeds' last points; "json": the whole document.
std::string format_curves(const json& curves, const std::string& format);

}  // namespace osil::metrics
