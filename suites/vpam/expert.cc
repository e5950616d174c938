// SPDX-License-Identifier: MIT
#include "suites/vpam/expert.h"

#include <algorithm>

namespace osil::vpam {

LatticePlanner::LatticePlanner(const World& world, LatticePoint origin)
    : dist_(kSide * kSide, -1), parent_(kSide * kSide, -1) {
  // Neighbour order up, down, left, right (the ray order) fixes the tie-breaking between equal-length paths.
  static constexpr int kMoves[4][2] = {{0, 1}, {0, -1}, {-1, 0}, {1, 0}};
  std::vector<LatticePoint> queue = {origin};
  dist_[index(origin)] = 0;
  for (size_t head = 0; head < queue.size(); ++head) {
    const LatticePoint p = queue[head];
    for (const auto& m : kMoves) {
      const LatticePoint q{p.x + m[0], p.y + m[1]};
      if (q.x < kMin || q.x > kMax || q.y < kMin || q.y > kMax || dist_[index(q)] >= 0) continue;
      if (world.any_contact(p.x, p.y, q.x, q.y)) continue;
      dist_[index(q)] = dist_[index(p)] + 1;
      parent_[index(q)] = index(p);
      queue.push_back(q);
    }
  }
}

std::vector<LatticePoint> LatticePlanner::path(LatticePoint p) const {
  std::vector<LatticePoint> out;
  if (distance(p) < 0) return out;
  for (int k = index(p); k >= 0; k = parent_[k]) out.push_back({k % kSide + kMin, k / kSide + kMin});
  std::reverse(out.begin(), out.end());
  return out;
}

std::vector<LatticePoint> LatticePlanner::goals(int min_steps, int max_steps) const {
  std::vector<LatticePoint> out;
  for (int k = 0; k < kSide * kSide; ++k)
    if (dist_[k] >= min_steps && dist_[k] <= max_steps) out.push_back({k % kSide + kMin, k / kSide + kMin});
  return out;
}

int LatticePlanner::reachable() const {
  return static_cast<int>(std::count_if(dist_.begin(), dist_.end(), [](int d) { return d >= 0; }));
}

}  // namespace osil::vpam
