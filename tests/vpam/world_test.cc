// SPDX-License-Identifier: MIT
#include "suites/vpam/world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

namespace osil::vpam {
namespace {

// A 4 x 4 box around the origin.
std::unique_ptr<World> make_box_world() {
  auto w = std::make_unique<World>();
  w->set_walls({{-2, -2, 2, -2}, {2, -2, 2, 2}, {2, 2, -2, 2}, {-2, 2, -2, -2}});
  return w;
}

TEST(WorldRays, DistancesInABox) {
  auto wp = make_box_world();
  World& w = *wp;
  float r[8];
  w.rays(0, 0, 5.0, 5.0 * std::sqrt(2.0), r);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(r[k], 2.0f, 1e-5);
  for (int k = 4; k < 8; ++k) EXPECT_NEAR(r[k], 2.0f * std::sqrt(2.0f), 1e-5);  // they reach the corners
  w.rays(1, 0.5, 5.0, 5.0 * std::sqrt(2.0), r);
  EXPECT_NEAR(r[0], 1.5f, 1e-5);             // up
  EXPECT_NEAR(r[1], 2.5f, 1e-5);             // down
  EXPECT_NEAR(r[2], 3.0f, 1e-5);             // left
  EXPECT_NEAR(r[3], 1.0f, 1e-5);             // right
  EXPECT_NEAR(r[5], std::sqrt(2.0f), 1e-5);  // up-right hits the right wall at (2, 1.5)
}

TEST(WorldRays, CappedAtTheRayLength) {
  auto wp = make_box_world();
  World& w = *wp;
  float r[8];
  w.rays(0, 0, 1.5, 1.5 * std::sqrt(2.0), r);
  for (int k = 0; k < 4; ++k) EXPECT_FLOAT_EQ(r[k], 1.5f);
  for (int k = 4; k < 8; ++k) EXPECT_NEAR(r[k], 1.5f * std::sqrt(2.0f), 1e-5);
  w.rays(0, 0, 1.5, 1.5, r);  // "equal" diagonal mode
  for (int k = 4; k < 8; ++k) EXPECT_FLOAT_EQ(r[k], 1.5f);
}

TEST(WorldRays, SeeObstacles) {
  auto wp = make_box_world();
  World& w = *wp;
  w.set_obstacles({{0.0, 1.0, 0.5, 0.25}});  // y in [0.75, 1.25]
  float r[8];
  w.rays(0, 0, 5.0, 5.0, r);
  EXPECT_NEAR(r[0], 0.75f, 1e-5);
  w.set_obstacles({});
  w.rays(0, 0, 5.0, 5.0, r);
  EXPECT_NEAR(r[0], 2.0f, 1e-5);
}

TEST(WorldRays, CollinearWallAheadIsSeen) {
  // A vertical wall on the ray's own line: Box2D's edge cast ignores parallel segments. collinear_rays=block
  // stops the ray there; the default (pass) lets it through as the authors' ray test does; movement always stops.
  World w;
  w.set_walls({{0, 1, 0, 3}});
  float r[8];
  w.rays(0, -1, 5.0, 5.0, r, /*collinear_block=*/true);
  EXPECT_NEAR(r[0], 2.0f, 1e-6);
  w.rays(0, -1, 5.0, 5.0, r);
  EXPECT_NEAR(r[0], 5.0f, 1e-6);
  EXPECT_TRUE(w.any_contact(0, -1, 0, 2));
}

TEST(WorldSweep, GrazingACornerIsContact) {
  World w;
  w.set_walls({{1, -1, 1, 1}});
  EXPECT_TRUE(w.any_contact(0, 2, 2, 0));         // passes exactly through the end point (1, 1)
  EXPECT_FALSE(w.any_contact(0, 2.01, 2, 0.01));  // passes just above it
  EXPECT_TRUE(w.any_contact(0, -2, 2, 0));        // through (1, -1)
}

TEST(WorldSweep, MovingAlongAWallIsContact) {
  World w;
  w.set_walls({{0, 0, 2, 0}});
  EXPECT_TRUE(w.any_contact(0.5, 0, 1.5, 0));           // on the wall
  EXPECT_TRUE(w.any_contact(-1, 0, 0, 0));              // ends at its end point
  EXPECT_TRUE(w.any_contact(-1, 0, 3, 0));              // over it
  EXPECT_FALSE(w.any_contact(-1, 0, -0.5, 0));          // collinear but short of it
  EXPECT_FALSE(w.any_contact(0.5, 0.001, 1.5, 0.001));  // parallel, beside it
  EXPECT_NEAR(w.first_contact(-1, 0, 3, 0), 0.25, 1e-7);
  EXPECT_NEAR(w.first_contact(3, 0, -1, 0), 0.25, 1e-7);  // from the other side: first touches x = 2
}

TEST(WorldSweep, SteppingExactlyOntoAWallIsContact) {
  World w;
  w.set_walls({{1, -1, 1, 1}});
  EXPECT_TRUE(w.any_contact(0, 0, 1, 0));
  EXPECT_NEAR(w.first_contact(0, 0, 1, 0), 1.0, 1e-7);
  EXPECT_FALSE(w.any_contact(0, 0, 0.999, 0));
  EXPECT_TRUE(w.any_contact(0, 0, 1.5, 0));
  EXPECT_NEAR(w.first_contact(0, 0, 2, 0), 0.5, 1e-7);
}

TEST(WorldSweep, ZeroLengthMotionHasNoContact) {
  auto wp = make_box_world();
  World& w = *wp;
  EXPECT_FALSE(w.any_contact(0.3, 0.3, 0.3, 0.3));
}

TEST(WorldSweep, ObstacleFacesAndEdgesAreContacts) {
  World w;
  w.set_walls({{-10, -10, 10, -10}});
  w.set_obstacles({{3.0, 0.0, 0.5, 0.5}});  // [2.5, 3.5] x [-0.5, 0.5]
  EXPECT_TRUE(w.any_contact(0, 0, 5, 0));
  EXPECT_NEAR(w.first_contact(0, 0, 5, 0), 0.5, 1e-6);
  EXPECT_TRUE(w.any_contact(0, 0.5, 5, 0.5));  // sliding along the top face
  EXPECT_FALSE(w.any_contact(0, 0.51, 5, 0.51));
  EXPECT_TRUE(w.any_contact(2, 1, 3, 0));  // into the top-left corner region
}

}  // namespace
}  // namespace osil::vpam
