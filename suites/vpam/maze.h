// SPDX-License-Identifier: MIT
// VPAM mazes: 12 x 12 cells of pitch 2 over the world square [-12, 12]^2 (world units). Walls are zero-thickness
// segments on even coordinates; cell centres sit on odd coordinates; corridors are 2 wide. The cells form a
// spanning tree (a "perfect" maze) and the 2 x 2 centre cells are opened into a room around the origin.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace osil::vpam {

/// A wall segment from (x0, y0) to (x1, y1) [world units].
struct Segment {
  double x0, y0, x1, y1;
};

enum class MazeAlgorithm {
  kDepthFirst,  ///< Randomised depth-first search (the paper, App. E.1). Default.
  kPrim,        ///< The authors' randomised Prim-style frontier growth (their generate_random_maze).
};

MazeAlgorithm parse_maze_algorithm(const std::string& name);  ///< "dfs" or "prim"; throws InputError.
std::string to_string(MazeAlgorithm a);

struct Maze {
  static constexpr int kCells = 12;      ///< Cells per side.
  static constexpr double kPitch = 2.0;  ///< Cell size [world units].
  static constexpr double kHalf = 12.0;  ///< The world is [-kHalf, kHalf]^2 [world units].
  // open_east[i][j]: no wall between cell (i, j) and (i + 1, j); open_north[i][j]: none between (i, j), (i, j + 1).
  // i is the column (x), j the row (y).
  std::array<std::array<bool, kCells>, kCells> open_east{};
  std::array<std::array<bool, kCells>, kCells> open_north{};

  /// Centre of cell (i, j) [world units].
  static double centre(int i) { return -kHalf + kPitch * (i + 0.5); }
  /// Wall segments: closed cell sides merged into maximal straight runs, plus the border.
  std::vector<Segment> walls() const;
  /// Number of open passages between neighbouring cells.
  int passages() const;
};

/// Generates a maze; deterministic in the seed. Without the centre room the cells form a spanning tree.
Maze generate_maze(uint64_t seed, MazeAlgorithm algorithm = MazeAlgorithm::kDepthFirst, bool centre_room = true);

}  // namespace osil::vpam
