// SPDX-License-Identifier: MIT
#include "suites/vpam/expert.h"

#include <gtest/gtest.h>

#include <cmath>

#include "suites/vpam/vpam_suite.h"

namespace osil::vpam {
namespace {

TEST(Expert, DemosAreUnitAxisStepsFromTheCentreWithinTheLengthRange) {
  const VpamConfig c = parse_setting("single-map/no-obstacles/coords");
  const Dataset d = generate_dataset(c, 0, "full");
  ASSERT_GT(d.demos.size(), 100u);
  for (const Demo& demo : d.demos) {
    EXPECT_GE(demo.length, c.min_demo_length);
    EXPECT_LE(demo.length, c.max_demo_length);
    EXPECT_EQ(demo.sim_states[0], 0.0);
    EXPECT_EQ(demo.sim_states[1], 0.0);
    for (int t = 0; t < demo.length; ++t) {
      const float ax = demo.actions[2 * t], ay = demo.actions[2 * t + 1];
      EXPECT_EQ(std::abs(ax) + std::abs(ay), 1.0f);
      if (t + 1 < demo.length) {
        EXPECT_EQ(demo.sim_states[2 * t] + ax, demo.sim_states[2 * t + 2]);
        EXPECT_EQ(demo.sim_states[2 * t + 1] + ay, demo.sim_states[2 * t + 3]);
      }
    }
    const int T = demo.length - 1;
    EXPECT_EQ(demo.sim_states[2 * T] + demo.actions[2 * T], demo.variant.params[0]);
    EXPECT_EQ(demo.sim_states[2 * T + 1] + demo.actions[2 * T + 1], demo.variant.params[1]);
  }
}

TEST(Expert, PathsAreShortest) {
  // In a tree maze with its one room, the lattice distance to a cell centre is 2 (into the room) plus 2 per cell.
  const Maze m = generate_maze(5);
  World w;
  w.set_walls(m.walls());
  const LatticePlanner p(w, {0, 0});
  EXPECT_EQ(p.distance({1, 1}), 2);
  EXPECT_EQ(p.distance({-1, -1}), 2);
  EXPECT_EQ(p.distance({0, 0}), 0);
  for (int x = -11; x <= 11; ++x)
    for (int y = -11; y <= 11; ++y) {
      const int dist = p.distance({x, y});
      if (dist < 0) continue;
      EXPECT_GE(dist, std::abs(x) + std::abs(y));  // never shorter than Manhattan
      const auto path = p.path({x, y});
      EXPECT_EQ(static_cast<int>(path.size()), dist + 1);
    }
  // Every cell centre is reachable (the maze is connected).
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) EXPECT_GE(p.distance({-11 + 2 * i, -11 + 2 * j}), 0);
}

TEST(Expert, EveryDemoSucceedsWhenReplayedWithoutNoise) {
  for (const char* setting : {"single-map/no-obstacles/coords", "multi-map/no-obstacles/no-coords"}) {
    const VpamConfig c = parse_setting(setting);
    const Dataset d = generate_dataset(c, 0, c.multi_map ? "smoke" : "full");
    VpamEnv env(c, maps_from_json(d.worlds, "test"));
    for (const Demo& demo : d.demos) {
      EpisodeSpec spec{&demo, 0, 0.0, 1};
      const float* obs = env.reset(spec);
      for (size_t k = 0; k < d.obs_dim; ++k) ASSERT_FLOAT_EQ(obs[k], demo.states[k]);  // obs matches the demo
      bool success = false;
      for (int t = 0; t < demo.length; ++t) {
        const StepResult& r = env.step(demo.action(t, 2));
        if (t + 1 < demo.length) {
          ASSERT_FALSE(r.terminated) << setting << " demo " << demo.id << " step " << t;
          for (size_t k = 0; k < d.obs_dim; ++k) ASSERT_FLOAT_EQ(r.obs[k], demo.state(t + 1, d.obs_dim)[k]);
        }
        success = r.info.success;
      }
      EXPECT_TRUE(success) << setting << " demo " << demo.id;
    }
  }
}

}  // namespace
}  // namespace osil::vpam
