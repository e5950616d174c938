// SPDX-License-Identifier: MIT
#include "ddt/curriculum.h"

#include <gtest/gtest.h>

#include <vector>

namespace osil::ddt {
namespace {

// Share of a fine, even grid of u in [0, 1) that picks each demo: the sampler's distribution, without randomness.
std::vector<double> pick_shares(const std::vector<double>& rates, int grid = 100000) {
  std::vector<double> share(rates.size(), 0.0);
  for (int k = 0; k < grid; ++k) share[static_cast<size_t>(pick_by_failure_rate(rates, (k + 0.5) / grid))] += 1.0;
  for (double& s : share) s /= grid;
  return share;
}

TEST(Curriculum, FailureRateIsTheShareOfFailuresAndOneBeforeAnyEpisode) {
  EXPECT_DOUBLE_EQ(failure_rate({}), 1.0);  // untried demos come first
  EXPECT_DOUBLE_EQ(failure_rate({1, 0, 0, 1}), 0.5);
  EXPECT_DOUBLE_EQ(failure_rate({0, 0, 0}), 0.0);
  EXPECT_DOUBLE_EQ(failure_rate({1}), 1.0);
}

TEST(Curriculum, DemosAreDrawnInProportionToTheirFailureRate) {
  const std::vector<double> rates = {0.2, 0.8, 0.0, 1.0};  // sum 2.0
  const std::vector<double> share = pick_shares(rates);
  EXPECT_NEAR(share[0], 0.1, 1e-3);
  EXPECT_NEAR(share[1], 0.4, 1e-3);
  EXPECT_NEAR(share[2], 0.0, 1e-3);  // a demo that never fails keeps only the 1e-6 floor
  EXPECT_NEAR(share[3], 0.5, 1e-3);
  EXPECT_GT(share[3], share[1]);  // the more a demo fails, the more often it is drawn
}

TEST(Curriculum, ARecordWithoutFailuresIsUniform) {
  const std::vector<double> share = pick_shares({0.0, 0.0, 0.0, 0.0});
  for (double s : share) EXPECT_NEAR(s, 0.25, 1e-3);
}

TEST(Curriculum, TheEndsOfTheDrawStayInRange) {
  EXPECT_EQ(pick_by_failure_rate({0.5, 0.5, 0.5}, 0.0), 0);
  EXPECT_EQ(pick_by_failure_rate({0.5, 0.5, 0.5}, 0.999999999), 2);
  EXPECT_EQ(pick_by_failure_rate({0.5, 0.5, 0.0}, 0.9999), 1);  // the last demo keeps only its 1e-6 floor
  EXPECT_EQ(pick_by_failure_rate({0.0}, 0.7), 0);
}

}  // namespace
}  // namespace osil::ddt
