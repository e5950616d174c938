// SPDX-License-Identifier: MIT
#include "metrics/stats.h"

#include <gtest/gtest.h>

#include <cmath>

namespace osil::metrics {
namespace {

TEST(Stats, MeanAndStandardErrorByHand) {
  EXPECT_DOUBLE_EQ(mean({0.2, 0.4, 0.6}), 0.4);
  // sample sd of {0.2, 0.4, 0.6} is 0.2; / sqrt(3)
  EXPECT_NEAR(standard_error({0.2, 0.4, 0.6}), 0.2 / std::sqrt(3.0), 1e-12);
  EXPECT_EQ(standard_error({0.7}), 0.0);
}

TEST(Stats, TrimmedMeanFollowsScipy) {
  // scipy.stats.trim_mean([1..8], 0.25) cuts int(2.0) = 2 from each end: mean(3, 4, 5, 6) = 4.5
  EXPECT_DOUBLE_EQ(trimmed_mean({8, 1, 7, 2, 6, 3, 5, 4}, 0.25), 4.5);
  EXPECT_DOUBLE_EQ(iqm({1, 2, 3, 4}), 2.5);
  // n = 3: int(0.75) = 0 cut, so the IQM of three seeds is their mean (as rliable computes it)
  EXPECT_DOUBLE_EQ(iqm({0.1, 0.5, 0.9}), 0.5);
  // n = 5: int(1.25) = 1 cut from each end
  EXPECT_DOUBLE_EQ(iqm({0, 10, 1, 2, 3}), 2.0);
}

TEST(Stats, PercentileFollowsNumpyLinear) {
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3, 4}, 25), 1.75);
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3, 4}, 100), 4.0);
  EXPECT_DOUBLE_EQ(percentile({4, 3, 2, 1}, 50), 2.5);
}

TEST(Stats, BootstrapIsSeededAndBracketsThePoint) {
  const std::vector<std::vector<double>> runs = {{0.8, 0.9, 0.85}, {0.2, 0.3, 0.1}, {0.5, 0.6, 0.55}};
  BootstrapDef def;
  def.reps = 2000;
  def.seed = 3;
  const Interval a = iqm_stratified_bootstrap(runs, def), b = iqm_stratified_bootstrap(runs, def);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  EXPECT_LE(a.low, a.point);
  EXPECT_GE(a.high, a.point);
  EXPECT_LT(a.high - a.low, 0.2);
  // Identical runs within each task: every resample is the same, so the interval collapses on the point.
  const Interval c = iqm_stratified_bootstrap({{0.3, 0.3}, {0.7, 0.7}}, def);
  EXPECT_DOUBLE_EQ(c.low, c.point);
  EXPECT_DOUBLE_EQ(c.high, c.point);
  // Stratified: a task's runs never mix with another's. One run per task gives a degenerate interval.
  const Interval d = iqm_stratified_bootstrap({{0.1}, {0.9}}, def);
  EXPECT_DOUBLE_EQ(d.low, 0.5);
  EXPECT_DOUBLE_EQ(d.high, 0.5);
}

TEST(Stats, BootstrapIntervalOfTwoValuesByHand) {
  // One task, runs {0, 1}: a resample of size 2 has mean 0 (p 1/4), 0.5 (1/2) or 1 (1/4); n = 2 trims nothing.
  BootstrapDef def;
  def.reps = 20000;
  def.confidence = 0.5;  // 25th and 75th percentiles: 0.5 and 0.5... up to interpolation at the boundary
  const Interval i = iqm_stratified_bootstrap({{0.0, 1.0}}, def);
  EXPECT_DOUBLE_EQ(i.point, 0.5);
  EXPECT_NEAR(i.low, 0.25, 0.26);
  EXPECT_NEAR(i.high, 0.75, 0.26);
  def.confidence = 0.95;
  const Interval w = iqm_stratified_bootstrap({{0.0, 1.0}}, def);
  EXPECT_DOUBLE_EQ(w.low, 0.0);
  EXPECT_DOUBLE_EQ(w.high, 1.0);
}

}  // namespace
}  // namespace osil::metrics
