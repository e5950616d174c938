// SPDX-License-Identifier: MIT
#include "suites/vpam/maze.h"

#include <utility>

#include "suites/core/error.h"
#include "suites/core/rng.h"

namespace osil::vpam {
namespace {

constexpr int N = Maze::kCells;

void open_between(Maze& m, int i, int j, int k, int l) {
  if (k == i + 1) m.open_east[i][j] = true;
  if (k == i - 1) m.open_east[k][l] = true;
  if (l == j + 1) m.open_north[i][j] = true;
  if (l == j - 1) m.open_north[k][l] = true;
}

// Neighbours in a fixed order (east, west, north, south) so generation depends only on the RNG stream.
int neighbours(int i, int j, std::array<std::pair<int, int>, 4>& out) {
  int n = 0;
  if (i + 1 < N) out[n++] = {i + 1, j};
  if (i - 1 >= 0) out[n++] = {i - 1, j};
  if (j + 1 < N) out[n++] = {i, j + 1};
  if (j - 1 >= 0) out[n++] = {i, j - 1};
  return n;
}

void carve_depth_first(Maze& m, Rng& rng) {
  std::array<std::array<bool, N>, N> visited{};
  const int i0 = static_cast<int>(rng.index(N)), j0 = static_cast<int>(rng.index(N));
  std::vector<std::pair<int, int>> stack = {{i0, j0}};
  visited[i0][j0] = true;
  std::array<std::pair<int, int>, 4> nb;
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    std::array<std::pair<int, int>, 4> fresh;
    int count = 0;
    const int n = neighbours(i, j, nb);
    for (int q = 0; q < n; ++q)
      if (!visited[nb[q].first][nb[q].second]) fresh[count++] = nb[q];
    if (count == 0) {
      stack.pop_back();
      continue;
    }
    const auto [k, l] = fresh[rng.index(static_cast<uint64_t>(count))];
    open_between(m, i, j, k, l);
    visited[k][l] = true;
    stack.push_back({k, l});
  }
}

// The authors' generator: a frontier grown from cell (0, 0); each step takes a uniformly random frontier cell and
// joins it to one uniformly chosen already-visited neighbour.
void carve_prim(Maze& m, Rng& rng) {
  std::array<std::array<bool, N>, N> visited{}, queued{};
  std::vector<std::pair<int, int>> frontier = {{0, 0}};
  queued[0][0] = true;
  std::array<std::pair<int, int>, 4> nb;
  while (!frontier.empty()) {
    const size_t pick = static_cast<size_t>(rng.index(frontier.size()));
    const auto [i, j] = frontier[pick];
    frontier[pick] = frontier.back();
    frontier.pop_back();
    visited[i][j] = true;
    std::array<std::pair<int, int>, 4> done;
    int count = 0;
    const int n = neighbours(i, j, nb);
    for (int q = 0; q < n; ++q) {
      const auto [k, l] = nb[q];
      if (visited[k][l]) {
        done[count++] = nb[q];
      } else if (!queued[k][l]) {
        queued[k][l] = true;
        frontier.push_back(nb[q]);
      }
    }
    if (count > 0) {
      const auto [k, l] = done[rng.index(static_cast<uint64_t>(count))];
      open_between(m, i, j, k, l);
    }
  }
}

}  // namespace

MazeAlgorithm parse_maze_algorithm(const std::string& name) {
  if (name == "dfs") return MazeAlgorithm::kDepthFirst;
  if (name == "prim") return MazeAlgorithm::kPrim;
  throw InputError("unknown maze generator '" + name + "'; expected one of: dfs, prim");
}

std::string to_string(MazeAlgorithm a) { return a == MazeAlgorithm::kPrim ? "prim" : "dfs"; }

Maze generate_maze(uint64_t seed, MazeAlgorithm algorithm, bool centre_room) {
  Maze m;
  Rng rng(seed);
  if (algorithm == MazeAlgorithm::kPrim) {
    carve_prim(m, rng);
  } else {
    carve_depth_first(m, rng);
  }
  if (!centre_room) return m;
  // The centre room: open the four internal sides of cells (5..6, 5..6).
  const int c = N / 2 - 1;
  m.open_east[c][c] = m.open_east[c][c + 1] = true;
  m.open_north[c][c] = m.open_north[c + 1][c] = true;
  return m;
}

int Maze::passages() const {
  int n = 0;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) n += (i + 1 < N && open_east[i][j]) + (j + 1 < N && open_north[i][j]);
  return n;
}

std::vector<Segment> Maze::walls() const {
  std::vector<Segment> out;
  const auto edge = [](int k) { return -kHalf + kPitch * k; };
  // Vertical walls on x = edge(i + 1), between columns i and i + 1, merged along y.
  for (int i = 0; i + 1 < N; ++i) {
    int run = -1;
    for (int j = 0; j <= N; ++j) {
      const bool closed = j < N && !open_east[i][j];
      if (closed && run < 0) run = j;
      if (!closed && run >= 0) {
        out.push_back({edge(i + 1), edge(run), edge(i + 1), edge(j)});
        run = -1;
      }
    }
  }
  // Horizontal walls on y = edge(j + 1), merged along x.
  for (int j = 0; j + 1 < N; ++j) {
    int run = -1;
    for (int i = 0; i <= N; ++i) {
      const bool closed = i < N && !open_north[i][j];
      if (closed && run < 0) run = i;
      if (!closed && run >= 0) {
        out.push_back({edge(run), edge(j + 1), edge(i), edge(j + 1)});
        run = -1;
      }
    }
  }
  // The border.
  out.push_back({-kHalf, -kHalf, kHalf, -kHalf});
  out.push_back({kHalf, -kHalf, kHalf, kHalf});
  out.push_back({kHalf, kHalf, -kHalf, kHalf});
  out.push_back({-kHalf, kHalf, -kHalf, -kHalf});
  return out;
}

}  // namespace osil::vpam
