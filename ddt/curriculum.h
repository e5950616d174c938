// SPDX-License-Identifier: MIT
// The authors' failure-rate task sampler (DdtConfig::curriculum; reference notes §7.3): which demo a training
// episode imitates, drawn in proportion to each demo's recent failure rate.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace osil::ddt {

/// Failure rate of one demo over its last training episodes (1 = failed): the share of failures, or 1 before any
/// episode, so untried demos come first, as the authors initialise their record.
inline double failure_rate(const std::vector<uint8_t>& last_outcomes) {
  if (last_outcomes.empty()) return 1.0;
  double failures = 0;
  for (uint8_t f : last_outcomes) failures += f;
  return failures / static_cast<double>(last_outcomes.size());
}

/// The demo whose cumulative weight first reaches u · (sum of weights), weights = failure rate + 1e-6 (so demos that
/// never fail keep a small chance and an all-zero record degrades to uniform). u is a uniform draw in [0, 1); the
/// caller draws it (and, with probability 0.1, a uniform demo instead), so the learner's random stream stays its own.
inline int pick_by_failure_rate(const std::vector<double>& failure_rates, double u) {
  const auto weight = [&](size_t i) { return failure_rates[i] + 1e-6; };
  const int n = static_cast<int>(failure_rates.size());
  double total = 0;
  for (size_t i = 0; i < failure_rates.size(); ++i) total += weight(i);
  double left = u * total;
  int demo = 0;
  for (; demo + 1 < n && (left -= weight(static_cast<size_t>(demo))) > 0; ++demo) {
  }
  return demo;
}

}  // namespace osil::ddt
