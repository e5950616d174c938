// SPDX-License-Identifier: MIT
#include "ddt/osil_reward.h"

#include <gtest/gtest.h>

#include <cmath>

namespace osil::ddt {
namespace {

// A straight demo: positions (0,0), (1,0), (2,0), actions (1,0) each; goal (3,0).
Demo line() {
  Demo d;
  d.length = 3;
  d.sim_states = {0, 0, 1, 0, 2, 0};
  d.actions = {1, 0, 1, 0, 1, 0};
  return d;
}

OsilRewardTerms paper(const Demo& d, double x, double y, float ax, float ay, double task = 0, bool end = false) {
  const double s[2] = {x, y};
  const float a[2] = {ax, ay};
  return osil_reward(OsilRewardDef{}, d, 2, 2, s, a, task, end);
}

TEST(OsilReward, PaperFormulaByHand) {
  const Demo d = line();
  // C state, on the demo, expert action: W = 1.
  EXPECT_DOUBLE_EQ(paper(d, 1, 0, 1, 0).reward, 1.0);
  // C state, standing still: the action term costs d_a^2 = 1, W = 0, so waiting never pays.
  EXPECT_DOUBLE_EQ(paper(d, 1, 0, 0, 0).reward, 0.0);
  // B state: one unit off the demo, turning back (0, -1): d^2 = 1, d_a^2 = 2, weight exp(-1).
  EXPECT_NEAR(paper(d, 1, 1, 0, -1).reward, 1.0 - (1.0 + 2.0 / std::exp(1.0)), 1e-12);
  // ... the same action with the expert's direction would cost d^2 + 0: the off-demo agent is not pushed to copy
  // the expert action blindly (its weight fell to 0.37).
  EXPECT_NEAR(paper(d, 1, 1, 1, 0).reward, 0.0, 1e-12);
  // A state: far from the demo, clipped at eta = 2: W = -1 whatever the action.
  EXPECT_DOUBLE_EQ(paper(d, 1, 3, 0, -1).reward, -1.0);
  EXPECT_DOUBLE_EQ(paper(d, 1, 3, 1, 0).reward, -1.0);
  // The task reward, scaled by alpha = 100.
  EXPECT_DOUBLE_EQ(paper(d, 2, 0, 1, 0, 1.0, true).reward, 101.0);
  EXPECT_DOUBLE_EQ(paper(d, 1, 3, 0, 1, -1.0, true).reward, -101.0);
  // Ties go to the earliest demo state.
  EXPECT_EQ(paper(d, 0.5, 0, 1, 0).nearest, 0);
  EXPECT_EQ(paper(d, 1.6, 0, 1, 0).nearest, 2);
}

TEST(OsilReward, AuthorsVariantByHand) {
  const Demo d = line();
  OsilRewardDef def;
  def.variant = RewardVariant::kAuthors;
  const auto r = [&](double x, double y, float ax, float ay, double task, bool end) {
    const double s[2] = {x, y};
    const float a[2] = {ax, ay};
    return osil_reward(def, d, 2, 2, s, a, task, end).reward;
  };
  EXPECT_NEAR(r(1, 0, 1, 0, 0, false), 0.1, 1e-12);  // perfect tracking step
  // m = d + exp(-d) d_a = 1 + e^-1 sqrt(2)
  const double m = 1.0 + std::exp(-1.0) * std::sqrt(2.0);
  EXPECT_NEAR(r(1, 1, 0, -1, 0, false), (1 - m) / 10, 1e-12);
  // Death there: progress bonus 20 (i* + 1) / T = 20 * 2 / 3, task -20.
  EXPECT_NEAR(r(1, 1, 0, -1, -1, true), (1 - m + 40.0 / 3 - 20) / 10, 1e-12);
  // Reaching the goal from the last demo state: (1 + 20 + 100) / 10 = 12.1 (reference notes §4).
  EXPECT_NEAR(r(2, 0, 1, 0, 1, true), 12.1, 1e-12);
}

// The authors' Meta-World reward: r_il = 1 - min(m, 2) / 2 - d_a' with d_a' = exp(-d_s) d_a, R_task 200, all / 10.
TEST(OsilReward, AuthorsRobotVariantByHand) {
  const Demo d = line();
  OsilRewardDef def;
  def.variant = parse_reward_variant("authors-robot");
  def.goal_reward = 200;
  EXPECT_TRUE(has_imitation_term(def.variant));
  EXPECT_EQ(to_string(def.variant), "authors-robot");
  const auto r = [&](double x, double y, float ax, float ay, double task, bool end) {
    const double s[2] = {x, y};
    const float a[2] = {ax, ay};
    return osil_reward(def, d, 2, 2, s, a, task, end).reward;
  };
  EXPECT_NEAR(r(1, 0, 1, 0, 0, false), 0.1, 1e-12);  // perfect tracking: (1 - 0 - 0) / 10
  const double da = std::exp(-1.0) * std::sqrt(2.0), m = 1.0 + da;
  EXPECT_NEAR(r(1, 1, 0, -1, 0, false), (1 - m / 2 - da) / 10, 1e-12);
  EXPECT_NEAR(r(2, 0, 1, 0, 1, true), (1 + 20 + 200) / 10.0, 1e-12);  // the goal from the last demo state
  // Far off (m > eta): the clipped penalty, no progress bonus.
  EXPECT_NEAR(r(1, 5, 1, 0, 0, true), (1 - 1 - std::exp(-5.0) * 0) / 10, 1e-12);
}

// Waiting on the demo path (zero action, |a_bar| = 1) earns 1 - 0 - 1 = 0 per step; a time-out there pays the
// progress bonus only under progress_bonus_at=end (the authors'); success and death pay it either way.
TEST(OsilReward, ProgressBonusOnTimeOutsIsAnOption) {
  const Demo d = line();
  OsilRewardDef def;
  def.variant = RewardVariant::kAuthors;
  const double s[2] = {1, 0};
  const float wait[2] = {0, 0};
  const auto timeout = [&] { return osil_reward(def, d, 2, 2, s, wait, 0, def.pays_bonus(false, true)).reward; };
  EXPECT_NEAR(osil_reward(def, d, 2, 2, s, wait, 0, def.pays_bonus(false, false)).reward, 0.0, 1e-12);
  EXPECT_NEAR(timeout(), 20.0 * 2 / 3 / 10, 1e-12);
  def.bonus_on_timeout = false;
  EXPECT_NEAR(timeout(), 0.0, 1e-12);
  EXPECT_NEAR(osil_reward(def, d, 2, 2, s, wait, -1, def.pays_bonus(true, false)).reward, (40.0 / 3 - 20) / 10, 1e-12);
}

TEST(OsilReward, TaskOnlyAblation) {
  const Demo d = line();
  OsilRewardDef def;
  def.variant = RewardVariant::kTaskOnly;
  const double s[2] = {1, 3};
  const float a[2] = {0, 0};
  EXPECT_DOUBLE_EQ(osil_reward(def, d, 2, 2, s, a, 0, false).reward, 0.0);
  EXPECT_DOUBLE_EQ(osil_reward(def, d, 2, 2, s, a, 1, true).reward, 100.0);
}

// The RL baselines' reward: the task reward on the authors' scale, far from the demo or on it alike.
TEST(OsilReward, TaskAuthorsVariantByHand) {
  const Demo d = line();
  OsilRewardDef def;
  def.variant = parse_reward_variant("task-authors");
  EXPECT_FALSE(has_imitation_term(def.variant));
  const float a[2] = {-1, 1};
  for (const double x : {0.0, 7.0}) {  // on the demo and 7 units off it: the same rewards
    const double s[2] = {x, 3};
    EXPECT_DOUBLE_EQ(osil_reward(def, d, 2, 2, s, a, 0, false).reward, 0.0);
    EXPECT_DOUBLE_EQ(osil_reward(def, d, 2, 2, s, a, 0, true).reward, 0.0);  // a time-out: no progress bonus
    EXPECT_DOUBLE_EQ(osil_reward(def, d, 2, 2, s, a, 1, true).reward, 10.0);
    EXPECT_DOUBLE_EQ(osil_reward(def, d, 2, 2, s, a, -1, true).reward, -2.0);
  }
  EXPECT_EQ(to_string(def.variant), "task-authors");
}

}  // namespace
}  // namespace osil::ddt
