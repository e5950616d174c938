// SPDX-License-Identifier: MIT
#include "suites/vpam/obstacles.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/broadphase/default_broadphase_callbacks.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>

namespace osil::vpam {
namespace {

// Walls have zero thickness; FCL needs a volume. 1e-4 is far below every gap that matters here.
constexpr double kWallThickness = 1e-4;
// The 2-D world is extruded to a slab of this height [world units].
constexpr double kSlab = 1.0;

fcl::CollisionObjectd make_box(const Rect& r) {
  auto geom = std::make_shared<fcl::Boxd>(2 * r.hx, 2 * r.hy, kSlab);
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = fcl::Vector3d(r.cx, r.cy, 0.0);
  return fcl::CollisionObjectd(geom, tf);
}

// Always GST_INDEP: the default GST_LIBCCD returns wrong box-box distances beyond about two box sizes
// (fcl issue #508, reproduced on Debian's 0.7.0).
fcl::CollisionRequestd collision_request() {
  fcl::CollisionRequestd req;
  req.gjk_solver_type = fcl::GST_INDEP;
  return req;
}

Rect bounds(double ax, double ay, double bx, double by, double cx, double cy, double dx, double dy) {
  const double x0 = std::min({ax, bx, cx, dx}), x1 = std::max({ax, bx, cx, dx});
  const double y0 = std::min({ay, by, cy, dy}), y1 = std::max({ay, by, cy, dy});
  return {(x0 + x1) / 2, (y0 + y1) / 2, (x1 - x0) / 2, (y1 - y0) / 2};
}

}  // namespace

struct ObstaclePlacer::Impl {
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> walls;
  fcl::DynamicAABBTreeCollisionManagerd manager;
};

ObstaclePlacer::ObstaclePlacer(const std::vector<Segment>& walls) : impl_(std::make_unique<Impl>()) {
  for (const Segment& s : walls) {
    const Rect r{(s.x0 + s.x1) / 2, (s.y0 + s.y1) / 2, std::max(std::abs(s.x1 - s.x0) / 2, kWallThickness / 2),
                 std::max(std::abs(s.y1 - s.y0) / 2, kWallThickness / 2)};
    impl_->walls.push_back(std::make_unique<fcl::CollisionObjectd>(make_box(r)));
    impl_->manager.registerObject(impl_->walls.back().get());
  }
  impl_->manager.setup();
}

ObstaclePlacer::~ObstaclePlacer() = default;

bool ObstaclePlacer::rect_hits_walls(const Rect& r) const {
  fcl::CollisionObjectd obj = make_box(r);
  fcl::DefaultCollisionData<double> data;
  data.request = collision_request();
  impl_->manager.collide(&obj, &data, fcl::DefaultCollisionFunction<double>);
  return data.result.isCollision();
}

bool ObstaclePlacer::rects_overlap(const Rect& a, const Rect& b) {
  fcl::CollisionObjectd oa = make_box(a), ob = make_box(b);
  fcl::CollisionResultd result;
  fcl::collide(&oa, &ob, collision_request(), result);
  return result.isCollision();
}

double ObstaclePlacer::rect_point_distance(const Rect& r, double x, double y) {
  fcl::CollisionObjectd box = make_box(r);
  auto point = std::make_shared<fcl::Sphered>(1e-6);
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = fcl::Vector3d(x, y, 0.0);
  fcl::CollisionObjectd sphere(point, tf);
  fcl::DistanceRequestd req;
  req.gjk_solver_type = fcl::GST_INDEP;
  fcl::DistanceResultd result;
  fcl::distance(&box, &sphere, req, result);
  // Penetration reports a non-positive distance; treat it as covered.
  return result.min_distance;
}

std::vector<Rect> ObstaclePlacer::place(const double* pos, const float* act, int T, const double start[2],
                                        const double goal[2], const ObstacleDef& def, Rng& rng, PlacementStats* stats,
                                        std::vector<int>* steps) const {
  std::vector<Rect> placed, gaps;
  if (steps) steps->clear();
  if (def.probability <= 0.0 || T < 5) return placed;
  // Only demo steps ahead of the start (nearest demo state by L1) are eligible.
  int begin = 0;
  double best = 1e300;
  for (int t = 0; t < T; ++t) {
    const double l1 = std::abs(pos[2 * t] - start[0]) + std::abs(pos[2 * t + 1] - start[1]);
    if (l1 < best) best = l1, begin = t;
  }
  int cooldown = 0;
  for (int i = 0; i <= T - 5; ++i) {
    if (static_cast<int>(placed.size()) >= def.max_count) break;
    if (i < begin) continue;
    const double* p1 = pos + 2 * (i + 1);
    const double* p2 = pos + 2 * (i + 2);
    if (std::max(std::abs(p1[0] - start[0]), std::abs(p1[1] - start[1])) < def.min_start_distance) continue;
    if (cooldown > 0) {
      --cooldown;
      continue;
    }
    const float* a0 = act + 2 * i;
    const float* a1 = act + 2 * (i + 1);
    const float* a2 = act + 2 * (i + 2);
    const bool straight = a0[0] == a1[0] && a0[1] == a1[1] && a1[0] == a2[0] && a1[1] == a2[1];
    if (!straight) continue;
    if (!rng.bernoulli(def.probability)) continue;

    const double lambda = rng.uniform(0.4, 0.6);
    const double px = lambda * p1[0] + (1 - lambda) * p2[0], py = lambda * p1[1] + (1 - lambda) * p2[1];
    const double norm = std::hypot(a1[0], a1[1]);
    const double ux = a1[0] / norm, uy = a1[1] / norm;                      // along the path
    double nx = a1[0] == 0.0f ? 1.0 : 0.0, ny = a1[0] == 0.0f ? 0.0 : 1.0;  // across it
    if (rng.bernoulli(0.5)) nx = -nx, ny = -ny;
    const bool blocking = rng.bernoulli(def.blocking_share);
    const double length = rng.uniform(def.length_min, def.length_max);
    const double ax = px + def.protrude * nx, ay = py + def.protrude * ny;
    const double side = blocking ? -def.reach : def.reach;
    const double bx = px + side * nx, by = py + side * ny;
    const Rect rect = bounds(ax, ay, bx, by, ax + length * ux, ay + length * uy, bx + length * ux, by + length * uy);
    if (stats) ++stats->candidates;

    // The free gap must open beside the near face A, away from the far face B (B may cut into the wall).
    const double away = blocking ? 1.0 : -1.0;
    const double gx0 = ax, gy0 = ay, gx1 = ax + away * def.min_gap * nx, gy1 = ay + away * def.min_gap * ny;
    const double mx = 0.1 * ux, my = 0.1 * uy;  // extend the gap a little along the path at both ends
    const Rect gap = bounds(gx0 - mx, gy0 - my, gx1 - mx, gy1 - my, gx0 + length * ux + mx, gy0 + length * uy + my,
                            gx1 + length * ux + mx, gy1 + length * uy + my);
    // Shrink the gap by a hair across the path so it does not count the rectangle's own face as contact.
    Rect gap_probe = gap;
    if (nx != 0.0) {
      gap_probe.hx -= 1e-6;
      gap_probe.cx += away * nx * 1e-6;
    } else {
      gap_probe.hy -= 1e-6;
      gap_probe.cy += away * ny * 1e-6;
    }

    if (rect_point_distance(rect, start[0], start[1]) < def.clearance ||
        rect_point_distance(rect, goal[0], goal[1]) < def.clearance) {
      if (stats) ++stats->rejected_cover;
      continue;
    }
    bool overlap = false;
    for (size_t k = 0; k < placed.size() && !overlap; ++k)
      overlap = rects_overlap(rect, placed[k]) || rects_overlap(rect, gaps[k]) || rects_overlap(gap_probe, placed[k]);
    if (overlap) {
      if (stats) ++stats->rejected_overlap;
      continue;
    }
    if (rect_hits_walls(gap_probe)) {
      if (stats) ++stats->rejected_gap;
      continue;
    }
    placed.push_back(rect);
    gaps.push_back(gap_probe);
    if (steps) steps->push_back(i);
    cooldown = def.cooldown;
  }
  return placed;
}

}  // namespace osil::vpam
