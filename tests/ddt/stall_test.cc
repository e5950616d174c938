// SPDX-License-Identifier: MIT
#include "ddt/stall.h"

#include <gtest/gtest.h>

namespace osil::ddt {
namespace {

TEST(ProgressWatch, AStallIsPatienceStepsWithoutANewFurthestDemoStep) {
  ProgressWatch w(3);
  EXPECT_FALSE(w.stalled_after(4));  // the first step sets the furthest step
  EXPECT_FALSE(w.stalled_after(4));  // 1 without advance
  EXPECT_FALSE(w.stalled_after(2));  // 2: going back does not count as progress
  EXPECT_FALSE(w.stalled_after(5));  // advanced: the count starts again
  EXPECT_EQ(w.furthest(), 5);
  EXPECT_FALSE(w.stalled_after(4));
  EXPECT_FALSE(w.stalled_after(5));  // back to the furthest is not past it
  EXPECT_TRUE(w.stalled_after(4));   // a two-state limit cycle stalls as waiting in place does
}

TEST(ProgressWatch, PatienceOneStallsOnTheFirstStepThatDoesNotAdvance) {
  ProgressWatch w(1);
  EXPECT_FALSE(w.stalled_after(0));
  EXPECT_FALSE(w.stalled_after(1));
  EXPECT_TRUE(w.stalled_after(1));
}

}  // namespace
}  // namespace osil::ddt
