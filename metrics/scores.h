// SPDX-License-Identifier: MIT
// Episode records and their summary per split and condition.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "suites/core/io.h"

namespace osil::metrics {

struct EpisodeRecord {
  std::string split;
  int demo = 0;       ///< Demo id in the dataset.
  int episode = 0;    ///< Episode index for that demo.
  uint64_t seed = 0;  ///< The episode seed (common to every learner).
  bool success = false, death = false, timeout = false;
  bool unstable = false;  ///< The simulator blew up (also a death); an optional column, present when one did.
  double ret = 0.0;       ///< Undiscounted task return.
  int steps = 0;
  int disturbances = 0;  ///< VPAM: obstacles placed.
  /// The demo's world (Variant::world): VPAM's map, the multi-task setting's task; -1 where a run file predates the
  /// column (it is optional in the episode table).
  int world = -1;
};

/// Conditions an episode falls in: "all", and "disturbed" (>= 1 disturbance) or "undisturbed".
/// Returns {split: {condition: {episodes, success_rate, death_rate, timeout_rate, return_mean, steps_mean,
/// success_steps_mean, disturbances_mean}}}, plus unstable_rate in every condition when any episode blew up (a
/// table without one summarises as it always has).
json summarize(const std::vector<EpisodeRecord>& episodes);
/// Column-wise episode table (compact in JSON) and back. The "world" column is written when every episode has one,
/// the "unstable" column when any episode blew up; both are read when present.
json episodes_to_json(const std::vector<EpisodeRecord>& episodes);
std::vector<EpisodeRecord> episodes_from_json(const json& j);

}  // namespace osil::metrics
