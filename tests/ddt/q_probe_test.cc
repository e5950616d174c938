// SPDX-License-Identifier: MIT
// DDT's critic diagnostics (ddt/q_probe.h).
#include "ddt/q_probe.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <utility>

namespace osil::ddt {
namespace {

// render --q-probe and the q-select imitator rank the same 32 moves: 16 directions 22.5 degrees apart, first at
// 0.5 world units and then at 1, starting along +x.
TEST(QProbe, PlanarProbeMovesAreSixteenDirectionsAtTwoLengths) {
  const std::vector<float> m = planar_probe_moves();
  ASSERT_EQ(m.size(), 64u);
  std::set<std::pair<long, long>> directions;
  for (int i = 0; i < 32; ++i) {
    const double dx = m[2 * i], dy = m[2 * i + 1];
    EXPECT_NEAR(std::hypot(dx, dy), i < 16 ? 0.5 : 1.0, 1e-6) << "move " << i;
    const int next = i % 16 == 15 ? i - 15 : i + 1;  // the next direction counter-clockwise, same length
    const double cross = dx * m[2 * next + 1] - dy * m[2 * next], dot = dx * m[2 * next] + dy * m[2 * next + 1];
    EXPECT_NEAR(std::atan2(cross, dot), M_PI / 8, 1e-6) << "move " << i;
    directions.insert({std::lround(dx * 1e4), std::lround(dy * 1e4)});
  }
  EXPECT_EQ(directions.size(), 32u);  // no move repeated
  EXPECT_FLOAT_EQ(m[0], 0.5f);        // along +x
  EXPECT_FLOAT_EQ(m[1], 0.0f);
  EXPECT_FLOAT_EQ(m[32], 1.0f);
}

}  // namespace
}  // namespace osil::ddt
