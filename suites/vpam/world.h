// SPDX-License-Identifier: MIT
// The VPAM physical world on Box2D 2.4: the walls of a map are one static body of two-sided edge fixtures; the
// unforeseen obstacles are static box fixtures on a second body, rebuilt per episode. The agent is a point, so
// collision is a swept segment: the step's motion is ray cast against every fixture.
#pragma once

#include <box2d/box2d.h>

#include <memory>
#include <unordered_map>
#include <vector>

#include "suites/vpam/maze.h"

namespace osil::vpam {

/// An axis-aligned rectangle: centre and half extents [world units].
struct Rect {
  double cx, cy, hx, hy;
};

/// Ray directions of the local view, in the authors' order: up, down, left, right, up-left, up-right,
/// down-left, down-right (unit x, y offsets; diagonals are scaled by the diagonal mode).
inline constexpr int kNumRays = 8;
inline constexpr int kRayDir[kNumRays][2] = {{0, 1}, {0, -1}, {-1, 0}, {1, 0}, {-1, 1}, {1, 1}, {-1, -1}, {1, -1}};

class World {
 public:
  World();
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  void set_walls(const std::vector<Segment>& walls);
  void set_obstacles(const std::vector<Rect>& obstacles);
  const std::vector<Segment>& walls() const { return walls_; }
  const std::vector<Rect>& obstacles() const { return obstacles_; }

  /// First contact of the closed segment p0 -> p1 with any wall or obstacle, as a fraction of the segment in
  /// [0, 1]; a value > 1 means no contact. Touching counts: grazing a corner, ending exactly on a wall and moving
  /// along a wall all are contacts. A zero-length segment has no contact (the point is already free).
  double first_contact(double x0, double y0, double x1, double y1) const;
  /// As first_contact, but stops at any contact (cheaper; used for the step's sweep).
  bool any_contact(double x0, double y0, double x1, double y1) const;
  /// The 8 ray distances from (x, y) [world units], each capped at its ray's length. Axis rays are `length`
  /// long; diagonal rays `diagonal_length` long. `collinear_block`: a ray along a wall's own line stops where it
  /// meets that wall end-on; false lets it pass, as the authors' ray test (which skips walls parallel to the ray)
  /// does. Movement always stops at such walls.
  void rays(double x, double y, double length, double diagonal_length, float* out, bool collinear_block = false) const;

 private:
  double cast(double x0, double y0, double x1, double y1, bool closest, bool collinear = true) const;
  // Box2D's edge ray cast ignores segments parallel to the ray, so collinear overlap with an axis-aligned wall is
  // found here: walls indexed by the coordinate of their line, as closed intervals along it.
  double collinear_contact(double x0, double y0, double x1, double y1) const;

  void flush_broadphase();

  std::unique_ptr<b2World> world_;
  b2Body* walls_body_ = nullptr;
  b2Body* obstacles_body_ = nullptr;
  std::vector<Segment> walls_;
  std::vector<Rect> obstacles_;
  std::unordered_map<float, std::vector<std::pair<float, float>>> vertical_walls_;    // x -> y intervals
  std::unordered_map<float, std::vector<std::pair<float, float>>> horizontal_walls_;  // y -> x intervals
};

}  // namespace osil::vpam
