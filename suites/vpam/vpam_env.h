// SPDX-License-Identifier: MIT
// VPAM (Valet Parking Assist in Maze): a point agent follows one demonstration from the maze centre to a goal,
// seeing only 8 ray distances (and optionally its coordinates), while unforeseen obstacles may block the path.
// One env class; every variant of the paper and of the authors' code is a field of VpamConfig.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "suites/core/env.h"
#include "suites/core/io.h"
#include "suites/vpam/obstacles.h"
#include "suites/vpam/world.h"

namespace osil::vpam {

enum class DiagonalRays {
  kScaled,  ///< Diagonal rays reach (+-L, +-L): sqrt(2) L long (the authors' unnormalised offsets). Default.
  kEqual,   ///< Diagonal rays are L long, like the axis rays.
};

/// A setting resolved to every number it implies. Setting strings are "<map>/<obstacles>/<coords>" optionally
/// followed by ":key=value,key=value" overrides (see docs/suites/vpam.md for the keys).
struct VpamConfig {
  std::string name;  ///< The full setting string this was parsed from.
  std::string base;  ///< Without overrides, e.g. "single-map/obstacles/coords".
  bool multi_map = false;
  bool obstacles = false;
  bool coords = true;
  double ray_length = 5.0;  ///< Axis ray length L [world units]; 1.5 in single-map/no-obstacles/coords.
  DiagonalRays diagonal = DiagonalRays::kScaled;
  int horizon = 100;           ///< Steps before truncation; the paper's text says 50 ("horizon=50").
  double goal_radius = 0.5;    ///< Success when a step ends this close to the goal [world units].
  double start_noise = 0.1;    ///< Uniform start noise half-width per coordinate at evaluation [world units].
  double reward_goal = 1.0;    ///< Task reward R_omega on success (the paper's c).
  double reward_death = -1.0;  ///< Task reward on death (the paper's -c).
  /// The authors' Prim-style mazes: their demo lengths match the paper's Table 14 (docs/fidelity.md).
  MazeAlgorithm maze = MazeAlgorithm::kPrim;
  /// A ray along a wall's line stops at a wall met end-on (true) or passes it as in the authors' ray test (false).
  bool collinear_rays_block = false;
  int min_demo_length = 10;  ///< Demo lengths kept [steps] (paper Table 14: 10-54).
  int max_demo_length = 54;
  int train_maps = 240;       ///< Multi-map: maps with seen / new_demo demos.
  int new_maps = 10;          ///< Multi-map: held-out maps (new_map split, test).
  int val_maps = 10;          ///< Multi-map: held-out maps of their own (val_map split), neither training nor new_map.
  int demos_per_map = 10;     ///< Multi-map: demos drawn per map (seen / new_demo on training maps).
  int val_demos_per_map = 1;  ///< Multi-map: one more goal per training map (val_demo split).
  /// Share of a training map's demos in `seen` and `val_demo`; the rest are `new_demo`. Single map: val_demo takes
  /// as many demos as new_demo, from the training side.
  double seen_share = 0.9;
  ObstacleDef obstacle;

  size_t obs_dim() const { return 8 + (coords ? 2 : 0); }
  double diagonal_length() const {
    return diagonal == DiagonalRays::kScaled ? ray_length * 1.4142135623730951 : ray_length;
  }
  json to_json() const;
  /// The fields that change the dataset (so a dataset can be checked against a setting).
  json dataset_json() const;
};

/// Parses a setting string; throws InputError naming the bad part and listing what is expected.
VpamConfig parse_setting(const std::string& setting);
/// The eight base settings, in display order.
const std::vector<std::string>& base_settings();

/// Maps as wall lists, parsed once from a dataset and shared by every env of it.
using MapSet = std::vector<std::vector<Segment>>;
std::shared_ptr<const MapSet> maps_from_json(const json& worlds, const std::string& source);
json maps_to_json(const std::vector<Segment>& walls, uint64_t seed, MazeAlgorithm algorithm);

class VpamEnv : public Env {
 public:
  VpamEnv(VpamConfig config, std::shared_ptr<const MapSet> maps);
  const Box& observation_space() const override { return obs_space_; }
  const Box& action_space() const override { return act_space_; }
  int horizon() const override { return config_.horizon; }
  const float* reset(const EpisodeSpec& spec) override;
  const StepResult& step(const float* action) override;
  size_t sim_dim() const override { return 2; }
  void sim_state(double* out) const override {
    out[0] = x_;
    out[1] = y_;
  }
  int disturbances() const override { return map_ < 0 ? 0 : static_cast<int>(world().obstacles().size()); }
  const std::vector<int>& disturbance_steps() const override { return obstacle_steps_; }

  // Introspection for rendering and tests.
  const VpamConfig& config() const { return config_; }
  const World& world() const { return *map_cache_[static_cast<size_t>(map_)]->world; }
  double x() const { return x_; }
  double y() const { return y_; }
  double goal_x() const { return goal_[0]; }
  double goal_y() const { return goal_[1]; }
  const PlacementStats& placement_stats() const { return stats_; }
  /// Writes the observation at (x, y) on the current world into out (obs_dim floats).
  void observe(double x, double y, float* out) const;

 private:
  void use_map(int map);
  World& world_mut() { return *map_cache_[static_cast<size_t>(map_)]->world; }

  // One Box2D world (and FCL wall tree) per map, built on first use: multi-map training and evaluation switch
  // maps between episodes, and rebuilding ~150 fixtures each time cost more than the episode itself.
  struct MapCache {
    std::unique_ptr<World> world;
    std::unique_ptr<ObstaclePlacer> placer;
  };

  VpamConfig config_;
  std::shared_ptr<const MapSet> maps_;
  std::vector<std::unique_ptr<MapCache>> map_cache_;
  int map_ = -1;
  Box obs_space_, act_space_;
  double x_ = 0, y_ = 0, goal_[2] = {0, 0};
  int t_ = 0;
  std::vector<float> obs_;
  StepResult result_;
  PlacementStats stats_;
  std::vector<int> obstacle_steps_;  ///< The demo step of each obstacle placed at reset (ObstaclePlacer::place).
};

}  // namespace osil::vpam
