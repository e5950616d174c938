// SPDX-License-Identifier: MIT
// Unforeseen obstacles (the paper's unforeseen change): rectangles dropped on straight stretches of the demo path
// ahead of the start, following the authors' placement rules, with every placement checked by FCL so that each
// episode stays solvable.
#pragma once

#include <memory>
#include <vector>

#include "suites/core/rng.h"
#include "suites/vpam/world.h"

namespace osil::vpam {

struct ObstacleDef {
  double probability = 0.1;         ///< Per eligible demo step.
  int max_count = 4;                ///< Per episode.
  double length_min = 1.1;          ///< Along the path [world units].
  double length_max = 1.3;          ///< Along the path [world units].
  double protrude = 0.35;           ///< How far past the demo line the near face sits [world units].
  double reach = 1.001;             ///< How far the far face sits from the demo line [world units].
  double blocking_share = 0.8;      ///< Share of obstacles that cover the demo line (the rest sit beside it).
  int cooldown = 4;                 ///< Demo steps skipped after a placement.
  double min_start_distance = 2.0;  ///< Chebyshev distance from the start to the obstacle's first demo point.
  double clearance = 0.5;           ///< Least FCL distance from the start and the goal [world units].
  double min_gap = 0.5;             ///< Least free width left beside the obstacle [world units].
};

struct PlacementStats {
  int candidates = 0;        ///< Draws that produced a rectangle.
  int rejected_cover = 0;    ///< Too close to the start or the goal.
  int rejected_overlap = 0;  ///< Overlapping an earlier obstacle or its gap.
  int rejected_gap = 0;      ///< No free gap beside it.
};

/// FCL geometry of one map's walls (thin boxes in a dynamic AABB tree), reused for every episode on that map.
class ObstaclePlacer {
 public:
  explicit ObstaclePlacer(const std::vector<Segment>& walls);
  ~ObstaclePlacer();
  ObstaclePlacer(const ObstaclePlacer&) = delete;
  ObstaclePlacer& operator=(const ObstaclePlacer&) = delete;

  /// Places obstacles for one episode. `positions` and `actions` are the demo's T x 2 arrays [world units];
  /// `start` is the episode's (noisy) start, `goal` its goal. Deterministic in the RNG state. `steps`, if given,
  /// receives for each obstacle the demo step i of its straight stretch (i, i+1, i+2): it lies 0.4-0.6 past i+1.
  std::vector<Rect> place(const double* positions, const float* actions, int length, const double start[2],
                          const double goal[2], const ObstacleDef& def, Rng& rng, PlacementStats* stats,
                          std::vector<int>* steps = nullptr) const;

  /// FCL queries (GST_INDEP), exposed for tests.
  bool rect_hits_walls(const Rect& r) const;
  static bool rects_overlap(const Rect& a, const Rect& b);
  static double rect_point_distance(const Rect& r, double x, double y);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace osil::vpam
