// SPDX-License-Identifier: MIT
#include "suites/vpam/vpam_suite.h"

#include <algorithm>
#include <iterator>

#include "suites/core/error.h"
#include "suites/core/rng.h"
#include "suites/vpam/expert.h"

namespace osil::vpam {
namespace {

constexpr const char* kExpert = "vpam-lattice-bfs";
constexpr int kExpertVersion = 1;
// Smoke datasets: small enough for tests to evaluate in seconds.
constexpr int kSmokeSingleMapDemos = 30;
constexpr int kSmokeTrainMaps = 8;
constexpr int kSmokeNewMaps = 2;
constexpr int kSmokeValMaps = 2;

uint64_t map_seed(uint64_t seed, int map) { return derive_seed(seed, "vpam/map", static_cast<uint64_t>(map)); }

}  // namespace

std::vector<Demo> expert_demos(const VpamConfig& config, const std::vector<Segment>& walls, int map_index,
                               uint64_t pick_seed, int max_demos) {
  World world;
  world.set_walls(walls);
  const LatticePlanner planner(world, {0, 0});
  std::vector<LatticePoint> goals = planner.goals(config.min_demo_length, config.max_demo_length);
  if (max_demos >= 0) {
    // Pick the goals before recording anything: recording costs 8 ray casts per demo state.
    Rng pick(pick_seed);
    pick.shuffle(goals);
    if (static_cast<int>(goals.size()) > max_demos) goals.resize(static_cast<size_t>(max_demos));
  }
  std::vector<Demo> demos;
  const size_t ds = config.obs_dim();
  for (const LatticePoint& goal : goals) {
    const std::vector<LatticePoint> path = planner.path(goal);
    Demo d;
    d.variant.world = map_index;
    d.variant.params = {static_cast<double>(goal.x), static_cast<double>(goal.y)};
    d.length = static_cast<int>(path.size()) - 1;
    d.states.resize(static_cast<size_t>(d.length) * ds);
    for (int t = 0; t < d.length; ++t) {
      // Demo states are observed on the obstacle-free map.
      world.rays(path[t].x, path[t].y, config.ray_length, config.diagonal_length(), d.states.data() + t * ds,
                 config.collinear_rays_block);
      if (config.coords) {
        d.states[t * ds + kNumRays] = static_cast<float>(path[t].x);
        d.states[t * ds + kNumRays + 1] = static_cast<float>(path[t].y);
      }
      d.actions.push_back(static_cast<float>(path[t + 1].x - path[t].x));
      d.actions.push_back(static_cast<float>(path[t + 1].y - path[t].y));
      d.sim_states.push_back(path[t].x);
      d.sim_states.push_back(path[t].y);
    }
    demos.push_back(std::move(d));
  }
  return demos;
}

Dataset generate_dataset(const VpamConfig& config, uint64_t seed, const std::string& scale) {
  if (scale != "full" && scale != "smoke")
    throw InputError("unknown dataset scale '" + scale + "'; expected one of: full, smoke");
  const bool smoke = scale == "smoke";
  Dataset d;
  d.suite = "vpam";
  d.setting = config.name;
  d.seed = seed;
  d.scale = scale;
  d.expert = kExpert;
  d.expert_version = kExpertVersion;
  d.obs_dim = config.obs_dim();
  d.act_dim = 2;
  d.sim_dim = 2;
  d.generator = config.dataset_json();
  d.worlds = json::array();
  std::vector<int> train_ids, new_map_ids, val_demo_ids, val_map_ids;
  const auto add = [&](std::vector<Demo>& from, std::vector<int>& ids) {
    for (Demo& demo : from) {
      demo.id = static_cast<int>(d.demos.size());
      ids.push_back(demo.id);
      d.demos.push_back(std::move(demo));
    }
  };
  const auto add_map = [&](int m) {
    const Maze maze = generate_maze(map_seed(seed, m), config.maze);
    const std::vector<Segment> walls = maze.walls();
    d.worlds.push_back(maps_to_json(walls, map_seed(seed, m), config.maze));
    return walls;
  };

  if (!config.multi_map) {
    const std::vector<Segment> walls = add_map(0);
    std::vector<Demo> demos =
        expert_demos(config, walls, 0, derive_seed(seed, "vpam/smoke-pick"), smoke ? kSmokeSingleMapDemos : -1);
    add(demos, train_ids);
  } else {
    // Maps 0.. are the training maps, then the new (test) maps, then the val maps; the val demos come last, so
    // adding them leaves every earlier demo's id and content as it was.
    const int train_maps = smoke ? kSmokeTrainMaps : config.train_maps;
    const int new_maps = smoke ? kSmokeNewMaps : config.new_maps;
    const int val_maps = smoke ? kSmokeValMaps : config.val_maps;
    std::vector<std::vector<Demo>> val_goals(static_cast<size_t>(train_maps));
    for (int m = 0; m < train_maps + new_maps; ++m) {
      const std::vector<Segment> walls = add_map(m);
      // The val goals are drawn with the training ones, from the same shuffle, so no goal is in both.
      const int training = m < train_maps ? config.val_demos_per_map : 0;
      std::vector<Demo> demos = expert_demos(config, walls, m, derive_seed(seed, "vpam/pick", static_cast<uint64_t>(m)),
                                             config.demos_per_map + training);
      if (training > 0 && static_cast<int>(demos.size()) > config.demos_per_map) {
        val_goals[static_cast<size_t>(m)].assign(std::make_move_iterator(demos.begin() + config.demos_per_map),
                                                 std::make_move_iterator(demos.end()));
        demos.resize(static_cast<size_t>(config.demos_per_map));
      }
      add(demos, m < train_maps ? train_ids : new_map_ids);
    }
    for (int m = train_maps + new_maps; m < train_maps + new_maps + val_maps; ++m) {
      const std::vector<Segment> walls = add_map(m);
      std::vector<Demo> demos = expert_demos(config, walls, m, derive_seed(seed, "vpam/pick", static_cast<uint64_t>(m)),
                                             config.demos_per_map);
      add(demos, val_map_ids);
    }
    for (std::vector<Demo>& demos : val_goals) add(demos, val_demo_ids);
  }
  Rng split(derive_seed(seed, "vpam/split"));
  split.shuffle(train_ids);
  const size_t n_train = static_cast<size_t>(config.seen_share * static_cast<double>(train_ids.size()));
  // The single map's val goals are held out from the training side, as many as the test split has: new_demo keeps
  // the same demos as without a val split.
  const size_t n_val = config.multi_map ? 0 : std::min(n_train, train_ids.size() - n_train);
  const auto at = [&](size_t i) { return train_ids.begin() + static_cast<long>(i); };
  d.splits["seen"].assign(train_ids.begin(), at(n_train - n_val));
  if (!config.multi_map) d.splits["val_demo"].assign(at(n_train - n_val), at(n_train));
  d.splits["new_demo"].assign(at(n_train), train_ids.end());
  if (config.multi_map) {
    d.splits["new_map"] = new_map_ids;
    d.splits["val_demo"] = val_demo_ids;
    d.splits["val_map"] = val_map_ids;
  }
  return d;
}

std::string VpamSuite::description() const {
  return "Valet Parking Assist in Maze (DDT paper): a point agent follows one demo through a 12x12-cell maze with "
         "8-ray local views; Box2D physics, FCL-checked unforeseen obstacles";
}

std::vector<SettingInfo> VpamSuite::settings() const {
  std::vector<SettingInfo> out;
  for (const std::string& name : base_settings()) {
    const VpamConfig c = parse_setting(name);
    std::string desc = c.multi_map ? "240 training maps x 10 demos, 10 new maps" : "one map, all its demos";
    desc += c.obstacles ? "; unforeseen obstacles on the demo path" : "; no obstacles";
    desc += c.coords ? "; rays + (x, y)" : "; rays only";
    desc += "; rays " + std::string(c.ray_length == 1.5 ? "1.5" : "5") + " long";
    out.push_back({name, desc});
  }
  return out;
}

json VpamSuite::success_definition() const {
  return {{"name", "goal_reached"},
          {"threshold", 0.5},
          {"unit", "world units"},
          {"when", "end of any step, before the horizon, without contact"}};
}

Dataset VpamSuite::generate_dataset(const std::string& setting, uint64_t seed, const std::string& scale) const {
  return vpam::generate_dataset(parse_setting(setting), seed, scale);
}

void VpamSuite::validate_dataset(const Dataset& d, const std::string& setting) const {
  const VpamConfig c = parse_setting(setting);
  if (d.suite != "vpam") throw InputError("dataset is for suite '" + d.suite + "', expected 'vpam'");
  if (d.obs_dim != c.obs_dim() || d.act_dim != 2 || d.sim_dim != 2)
    throw InputError("dataset has obs_dim " + std::to_string(d.obs_dim) + ", act_dim " + std::to_string(d.act_dim) +
                     ", sim_dim " + std::to_string(d.sim_dim) + "; setting '" + setting + "' expects " +
                     std::to_string(c.obs_dim()) + ", 2, 2");
  const json want = c.dataset_json();
  for (const char* key : {"multi_map", "coords", "ray_length", "diagonal"}) {
    if (!d.generator.contains(key) || d.generator[key] != want[key])
      throw InputError(std::string("dataset was generated with ") + key + " = " +
                       (d.generator.contains(key) ? d.generator[key].dump() : "(missing)") + " but setting '" +
                       setting + "' needs " + want[key].dump());
  }
  const auto maps = maps_from_json(d.worlds, d.setting);
  for (const Demo& demo : d.demos)
    if (demo.variant.params.size() != 2)
      throw InputError("dataset demo " + std::to_string(demo.id) + " must have 2 params (the goal x, y)");
}

std::unique_ptr<Env> VpamSuite::make_env(const std::string& setting, const Dataset& d) const {
  return std::make_unique<VpamEnv>(parse_setting(setting), maps_from_json(d.worlds, d.setting));
}

OSIL_REGISTER_SUITE(VpamSuite, "vpam");

}  // namespace osil::vpam
