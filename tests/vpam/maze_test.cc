// SPDX-License-Identifier: MIT
#include "suites/vpam/maze.h"

#include <gtest/gtest.h>

#include <cmath>
#include <queue>

namespace osil::vpam {
namespace {

constexpr int N = Maze::kCells;

int connected_cells(const Maze& m) {
  std::vector<bool> seen(N * N, false);
  std::queue<std::pair<int, int>> q;
  q.push({0, 0});
  seen[0] = true;
  int count = 0;
  while (!q.empty()) {
    auto [i, j] = q.front();
    q.pop();
    ++count;
    const auto visit = [&](int k, int l, bool open) {
      if (open && !seen[k * N + l]) seen[k * N + l] = true, q.push({k, l});
    };
    if (i + 1 < N) visit(i + 1, j, m.open_east[i][j]);
    if (i > 0) visit(i - 1, j, m.open_east[i - 1][j]);
    if (j + 1 < N) visit(i, j + 1, m.open_north[i][j]);
    if (j > 0) visit(i, j - 1, m.open_north[i][j - 1]);
  }
  return count;
}

class MazeAlgorithms : public ::testing::TestWithParam<MazeAlgorithm> {};

TEST_P(MazeAlgorithms, WithoutRoomIsASpanningTree) {
  for (uint64_t seed = 0; seed < 50; ++seed) {
    const Maze m = generate_maze(seed, GetParam(), /*centre_room=*/false);
    EXPECT_EQ(m.passages(), N * N - 1) << "seed " << seed;  // a tree on 144 cells has 143 edges
    EXPECT_EQ(connected_cells(m), N * N) << "seed " << seed;
  }
}

TEST_P(MazeAlgorithms, CentreRoomIsOpenAndAddsLoops) {
  for (uint64_t seed = 0; seed < 50; ++seed) {
    const Maze m = generate_maze(seed, GetParam());
    const int c = N / 2 - 1;
    EXPECT_TRUE(m.open_east[c][c] && m.open_east[c][c + 1] && m.open_north[c][c] && m.open_north[c + 1][c]);
    EXPECT_GE(m.passages(), N * N);  // at least one loop through the room
    EXPECT_LE(m.passages(), N * N - 1 + 4);
    // No wall touches the room's interior (-2, 2)^2 except its border.
    for (const Segment& s : m.walls()) {
      const bool vertical = s.x0 == s.x1;
      if (vertical && std::abs(s.x0) < 2) {
        EXPECT_FALSE(std::min(s.y0, s.y1) < 2 && std::max(s.y0, s.y1) > -2);
      }
      if (!vertical && std::abs(s.y0) < 2) {
        EXPECT_FALSE(std::min(s.x0, s.x1) < 2 && std::max(s.x0, s.x1) > -2);
      }
    }
  }
}

TEST_P(MazeAlgorithms, WallsAreAxisAlignedOnEvenCoordinatesInsideTheWorld) {
  const Maze m = generate_maze(3, GetParam());
  const auto walls = m.walls();
  ASSERT_FALSE(walls.empty());
  for (const Segment& s : walls) {
    EXPECT_TRUE(s.x0 == s.x1 || s.y0 == s.y1);
    for (double v : {s.x0, s.y0, s.x1, s.y1}) {
      EXPECT_EQ(std::fmod(std::abs(v), 2.0), 0.0) << v;
      EXPECT_LE(std::abs(v), Maze::kHalf);
    }
  }
}

TEST_P(MazeAlgorithms, DeterministicInTheSeed) {
  const auto a = generate_maze(11, GetParam()).walls(), b = generate_maze(11, GetParam()).walls();
  const auto c = generate_maze(12, GetParam()).walls();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i)
    EXPECT_TRUE(a[i].x0 == b[i].x0 && a[i].y0 == b[i].y0 && a[i].x1 == b[i].x1 && a[i].y1 == b[i].y1);
  bool differ = a.size() != c.size();
  for (size_t i = 0; !differ && i < a.size(); ++i)
    differ = a[i].x0 != c[i].x0 || a[i].y0 != c[i].y0 || a[i].x1 != c[i].x1;
  EXPECT_TRUE(differ);
}

INSTANTIATE_TEST_SUITE_P(Vpam, MazeAlgorithms, ::testing::Values(MazeAlgorithm::kDepthFirst, MazeAlgorithm::kPrim));

TEST(Maze, DepthFirstHasLongerCorridorsThanPrim) {
  // DFS mazes have few dead ends and long corridors; Prim's have many short dead ends. Count dead-end cells.
  const auto dead_ends = [](const Maze& m) {
    int n = 0;
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) {
        const int deg = (i + 1 < N && m.open_east[i][j]) + (i > 0 && m.open_east[i - 1][j]) +
                        (j + 1 < N && m.open_north[i][j]) + (j > 0 && m.open_north[i][j - 1]);
        n += deg == 1;
      }
    return n;
  };
  int dfs = 0, prim = 0;
  for (uint64_t s = 0; s < 20; ++s) {
    dfs += dead_ends(generate_maze(s, MazeAlgorithm::kDepthFirst));
    prim += dead_ends(generate_maze(s, MazeAlgorithm::kPrim));
  }
  EXPECT_LT(dfs, prim);
}

}  // namespace
}  // namespace osil::vpam
