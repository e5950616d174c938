// SPDX-License-Identifier: MIT
#include "suites/vpam/obstacles.h"

#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <queue>

#include "benchmark/runner.h"
#include "suites/vpam/vpam_suite.h"

namespace osil::vpam {
namespace {

// fcl issue #508: two 1 m cubes 4 m apart (centre to centre) are 3 m apart. GST_INDEP gets it right on Debian's
// 0.7.0; the default GST_LIBCCD reports about 3.162. The placer always asks for GST_INDEP.
TEST(Fcl, IndepSolverGetsBoxBoxDistanceRight) {
  auto box = std::make_shared<fcl::Boxd>(1, 1, 1);
  fcl::Transform3d ta = fcl::Transform3d::Identity(), tb = fcl::Transform3d::Identity();
  tb.translation() = fcl::Vector3d(0, 4.0, 0);
  fcl::CollisionObjectd a(box, ta), b(box, tb);
  fcl::DistanceRequestd req;
  req.gjk_solver_type = fcl::GST_INDEP;
  fcl::DistanceResultd res;
  fcl::distance(&a, &b, req, res);
  EXPECT_NEAR(res.min_distance, 3.0, 1e-6);
}

TEST(Fcl, RectQueries) {
  const Rect r{0, 0, 1.0, 0.5};
  EXPECT_NEAR(ObstaclePlacer::rect_point_distance(r, 3.0, 0.0), 2.0, 1e-4);
  EXPECT_NEAR(ObstaclePlacer::rect_point_distance(r, 0.0, 2.5), 2.0, 1e-4);
  EXPECT_LE(ObstaclePlacer::rect_point_distance(r, 0.2, 0.1), 0.0);  // inside
  EXPECT_TRUE(ObstaclePlacer::rects_overlap(r, {1.5, 0, 0.6, 0.1}));
  EXPECT_FALSE(ObstaclePlacer::rects_overlap(r, {2.5, 0, 0.6, 0.1}));
  ObstaclePlacer placer({{-5, 1, 5, 1}});
  EXPECT_TRUE(placer.rect_hits_walls({0, 0.9, 0.5, 0.2}));
  EXPECT_FALSE(placer.rect_hits_walls({0, 0.5, 0.5, 0.2}));
}

struct Episode {
  const Demo* demo;
  std::vector<Rect> obstacles;
  double start[2];
};

class ObstacleEpisodes : public ::testing::Test {
 protected:
  void SetUp() override {
    config = parse_setting("multi-map/obstacles/coords");
    dataset = generate_dataset(config, 0, "smoke");
    env = std::make_unique<VpamEnv>(config, maps_from_json(dataset.worlds, "test"));
  }
  VpamConfig config;
  Dataset dataset;
  std::unique_ptr<VpamEnv> env;
};

TEST_F(ObstacleEpisodes, InvariantsHoldOnManyEpisodes) {
  int placed = 0, episodes = 0;
  for (const Demo& demo : dataset.demos) {
    for (uint64_t e = 0; e < 10; ++e) {
      EpisodeSpec spec{&demo, 0, 0.1, derive_seed(1, "obstacle-test", demo.id, e)};
      env->reset(spec);
      ++episodes;
      const auto& obs = env->world().obstacles();
      ASSERT_LE(obs.size(), 4u);
      placed += static_cast<int>(obs.size());
      for (size_t i = 0; i < obs.size(); ++i) {
        const Rect& r = obs[i];
        const double along = std::max(r.hx, r.hy) * 2, across = std::min(r.hx, r.hy) * 2;
        // 1.1-1.3 along the path; 1.351 across (blocking) or 0.651 (beside the path).
        const bool long_along = along >= 1.1 - 1e-9 && along <= 1.3 + 1e-9;
        const bool long_across = std::abs(along - 1.351) < 1e-9 && across >= 1.1 - 1e-9 && across <= 1.3 + 1e-9;
        EXPECT_TRUE(long_along || long_across) << along << " x " << across;
        EXPECT_GE(ObstaclePlacer::rect_point_distance(r, env->x(), env->y()), config.obstacle.clearance);
        EXPECT_GE(ObstaclePlacer::rect_point_distance(r, env->goal_x(), env->goal_y()), config.obstacle.clearance);
        for (size_t j = 0; j < i; ++j) EXPECT_FALSE(ObstaclePlacer::rects_overlap(r, obs[j]));
        // Its demo step i: the obstacle lies across the path between demo states i+1 and i+3 (on it or beside it).
        ASSERT_EQ(env->disturbance_steps().size(), obs.size());
        const int at = env->disturbance_steps()[i];
        ASSERT_LE(at + 3, demo.length - 1);
        const auto dist = [&](int t) {
          return ObstaclePlacer::rect_point_distance(r, demo.sim_states[2 * t], demo.sim_states[2 * t + 1]);
        };
        EXPECT_LE(dist(at + 2), 0.35 + 1e-9);
        EXPECT_GT(dist(at + 1), 0.05);
        EXPECT_GT(dist(at + 3), 0.05);
      }
    }
  }
  // About 0.1 per eligible step: many episodes carry obstacles, none more than 4.
  EXPECT_GT(placed, episodes / 4);
}

TEST_F(ObstacleEpisodes, SameSeedSameObstaclesAndDisturbOffMeansNone) {
  // The longest demo: it has straight stretches where obstacles go.
  const Demo& demo = *std::max_element(dataset.demos.begin(), dataset.demos.end(),
                                       [](const Demo& a, const Demo& b) { return a.length < b.length; });
  EpisodeSpec spec{&demo, 0, 0.1, 77};
  int found = 0;
  for (uint64_t s = 0; s < 50 && !found; ++s) {
    spec.seed = s;
    env->reset(spec);
    found = env->disturbances();
  }
  ASSERT_GT(found, 0);
  const auto first = env->world().obstacles();
  env->reset(spec);
  ASSERT_EQ(env->world().obstacles().size(), first.size());
  for (size_t i = 0; i < first.size(); ++i) EXPECT_EQ(env->world().obstacles()[i].cx, first[i].cx);
  spec.disturb = false;
  env->reset(spec);
  EXPECT_EQ(env->disturbances(), 0);
}

// Breadth-first search on a 0.25 grid (offset so no node lies on a wall line) with 8-neighbour moves, every move
// checked by the env's own swept contact test: is the goal disc reachable from the start?
bool solvable(const World& w, double sx, double sy, double gx, double gy, double radius) {
  constexpr double h = 0.25;
  const int n = static_cast<int>(24 / h);
  const auto coord = [&](int i) { return -12 + h / 2 + i * h; };
  std::vector<char> seen(static_cast<size_t>(n * n), 0);
  std::queue<int> q;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (std::hypot(coord(i) - sx, coord(j) - sy) < 0.3 && !w.any_contact(sx, sy, coord(i), coord(j))) {
        seen[static_cast<size_t>(i * n + j)] = 1;
        q.push(i * n + j);
      }
  while (!q.empty()) {
    const int k = q.front();
    q.pop();
    const int i = k / n, j = k % n;
    const double x = coord(i), y = coord(j);
    if (std::hypot(x - gx, y - gy) <= radius && !w.any_contact(x, y, gx, gy)) return true;
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj) {
        const int a = i + di, b = j + dj;
        if ((di || dj) && a >= 0 && b >= 0 && a < n && b < n && !seen[static_cast<size_t>(a * n + b)] &&
            !w.any_contact(x, y, coord(a), coord(b))) {
          seen[static_cast<size_t>(a * n + b)] = 1;
          q.push(a * n + b);
        }
      }
  }
  return false;
}

TEST_F(ObstacleEpisodes, EveryEpisodeWithObstaclesStaysSolvable) {
  int checked = 0, blocked_demo_line = 0;
  for (const Demo& demo : dataset.demos) {
    for (uint64_t e = 0; e < 4 && checked < 120; ++e) {
      EpisodeSpec spec{&demo, 0, 0.1, derive_seed(2, "solvable", demo.id, e)};
      env->reset(spec);
      if (env->disturbances() == 0) continue;
      ++checked;
      EXPECT_TRUE(solvable(env->world(), env->x(), env->y(), env->goal_x(), env->goal_y(), config.goal_radius))
          << "demo " << demo.id << " episode " << e;
      // Replaying the demo exactly from its noise-free start hits a blocking obstacle.
      for (int t = 0; t < demo.length; ++t) {
        const double* p = demo.sim_states.data() + 2 * t;
        if (env->world().any_contact(p[0], p[1], p[0] + demo.actions[2 * t], p[1] + demo.actions[2 * t + 1])) {
          ++blocked_demo_line;
          break;
        }
      }
    }
  }
  EXPECT_GE(checked, 60);
  EXPECT_GT(blocked_demo_line, checked / 2);  // most obstacles (80% of them) cover the demo line
}

}  // namespace
}  // namespace osil::vpam
