// SPDX-License-Identifier: MIT
// The VPAM expert: breadth-first search with full map knowledge over the unit lattice of integer points, every
// move checked with the same swept-segment contact test the env uses. In a corridor maze this is the cell graph
// with two unit steps per cell (centre -> passage midpoint -> centre), so demos are axis-aligned unit moves.
#pragma once

#include <vector>

#include "suites/vpam/world.h"

namespace osil::vpam {

struct LatticePoint {
  int x, y;  ///< [world units]
  bool operator==(const LatticePoint& o) const { return x == o.x && y == o.y; }
};

/// Shortest unit-step paths from one origin to every lattice point of the world, on the obstacle-free map.
class LatticePlanner {
 public:
  static constexpr int kMin = -11, kMax = 11;  ///< Lattice extent [world units]; the border is at +-12.
  static constexpr int kSide = kMax - kMin + 1;

  LatticePlanner(const World& world, LatticePoint origin);
  /// Steps from the origin; -1 when unreachable.
  int distance(LatticePoint p) const { return dist_[index(p)]; }
  /// Points origin .. p inclusive (empty when unreachable).
  std::vector<LatticePoint> path(LatticePoint p) const;
  /// Every reachable point with distance in [min_steps, max_steps], in lattice order (y, then x).
  std::vector<LatticePoint> goals(int min_steps, int max_steps) const;
  int reachable() const;

  static int index(LatticePoint p) { return (p.y - kMin) * kSide + (p.x - kMin); }

 private:
  std::vector<int> dist_;
  std::vector<int> parent_;
};

}  // namespace osil::vpam
