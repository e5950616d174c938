// SPDX-License-Identifier: MIT
// Checks shared by the tests of the kit learners (ddt, dcrl, cbmrl, trans4osil).
#pragma once

#include <gtest/gtest.h>

#include "benchmark/learner.h"

namespace osil::testing {

/// Two learners' imitators give bit-identical actions along every state of a demo (VPAM: 10-d observations, 2-d
/// actions).
inline void expect_same_actions(const Learner& a, const Learner& b, const Demo& demo) {
  auto ia = a.imitator(demo), ib = b.imitator(demo);
  float x[2], y[2];
  for (int t = 0; t < demo.length; ++t) {
    ia->act(demo.state(t, 10), x);
    ib->act(demo.state(t, 10), y);
    EXPECT_EQ(x[0], y[0]) << "step " << t;
    EXPECT_EQ(x[1], y[1]) << "step " << t;
  }
}

}  // namespace osil::testing
