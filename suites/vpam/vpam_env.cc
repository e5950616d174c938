// SPDX-License-Identifier: MIT
#include "suites/vpam/vpam_env.h"

#include <cmath>

#include "suites/core/error.h"

namespace osil::vpam {
namespace {

// Setting overrides: the shared bounded parsers, with the setting named in the message.
double parse_number(const std::string& setting, const std::string& key, const std::string& value, double lo,
                    double hi) {
  return parse_number_in("setting '" + setting + "': option " + key, value, lo, hi);
}

int parse_int(const std::string& setting, const std::string& key, const std::string& value, int lo, int hi) {
  return static_cast<int>(parse_integer_in("setting '" + setting + "': option " + key, value, lo, hi));
}

const char* kOptionKeys =
    "horizon, ray_length, diagonal, maze, goal_radius, start_noise, reward_goal, reward_death, min_demo_length, "
    "max_demo_length, train_maps, new_maps, val_maps, demos_per_map, collinear_rays, obstacle_probability, "
    "obstacle_max";

}  // namespace

const std::vector<std::string>& base_settings() {
  static const std::vector<std::string> names = {"single-map/no-obstacles/coords", "single-map/no-obstacles/no-coords",
                                                 "single-map/obstacles/coords",    "single-map/obstacles/no-coords",
                                                 "multi-map/no-obstacles/coords",  "multi-map/no-obstacles/no-coords",
                                                 "multi-map/obstacles/coords",     "multi-map/obstacles/no-coords"};
  return names;
}

VpamConfig parse_setting(const std::string& setting) {
  VpamConfig c;
  c.name = setting;
  const SettingOverrides parts = split_setting(setting, kOptionKeys);
  c.base = parts.base;
  bool known = false;
  for (const std::string& b : base_settings()) known |= b == c.base;
  if (!known)
    throw InputError("unknown setting '" + c.base + "' for suite 'vpam'; expected one of: " + join(base_settings()) +
                     " (optionally followed by :key=value,... overrides)");
  c.multi_map = c.base.rfind("multi-map", 0) == 0;
  c.obstacles = c.base.find("/obstacles/") != std::string::npos;
  c.coords = c.base.size() < 9 || c.base.compare(c.base.size() - 9, 9, "no-coords") != 0;
  // The paper (App. E.1): "for the simplest task where coordinates are provided and no obstacles exist, the local
  // view length is 1.5; otherwise 5". We read "the simplest task" as single-map/no-obstacles/coords.
  c.ray_length = (!c.multi_map && !c.obstacles && c.coords) ? 1.5 : 5.0;
  if (!c.obstacles) c.obstacle.probability = 0.0;

  for (const auto& [key, value] : parts.items) {
    if (key == "horizon")
      c.horizon = parse_int(setting, key, value, 1, 10000);
    else if (key == "ray_length")
      c.ray_length = parse_number(setting, key, value, 0.01, 48);
    else if (key == "diagonal") {
      if (value == "scaled")
        c.diagonal = DiagonalRays::kScaled;
      else if (value == "equal")
        c.diagonal = DiagonalRays::kEqual;
      else
        throw InputError("setting '" + setting + "': diagonal=" + value + " must be one of: scaled, equal");
    } else if (key == "maze")
      c.maze = parse_maze_algorithm(value);
    else if (key == "goal_radius")
      c.goal_radius = parse_number(setting, key, value, 0.01, 5);
    else if (key == "start_noise")
      c.start_noise = parse_number(setting, key, value, 0, 0.5);
    else if (key == "reward_goal")
      c.reward_goal = parse_number(setting, key, value, -1e6, 1e6);
    else if (key == "reward_death")
      c.reward_death = parse_number(setting, key, value, -1e6, 1e6);
    else if (key == "min_demo_length")
      c.min_demo_length = parse_int(setting, key, value, 1, 500);
    else if (key == "max_demo_length")
      c.max_demo_length = parse_int(setting, key, value, 1, 500);
    else if (key == "train_maps")
      c.train_maps = parse_int(setting, key, value, 1, 100000);
    else if (key == "new_maps")
      c.new_maps = parse_int(setting, key, value, 0, 100000);
    else if (key == "val_maps")
      c.val_maps = parse_int(setting, key, value, 0, 100000);
    else if (key == "demos_per_map")
      c.demos_per_map = parse_int(setting, key, value, 1, 1000);
    else if (key == "collinear_rays") {
      if (value != "pass" && value != "block")
        throw InputError("setting '" + setting + "': collinear_rays=" + value + " must be one of: pass, block");
      c.collinear_rays_block = value == "block";
    } else if (key == "obstacle_probability") {
      if (!c.obstacles) throw InputError("setting '" + setting + "': obstacle_probability needs an obstacles setting");
      c.obstacle.probability = parse_number(setting, key, value, 0, 1);
    } else if (key == "obstacle_max")
      c.obstacle.max_count = parse_int(setting, key, value, 0, 100);
    else
      throw InputError("setting '" + setting + "': unknown option '" + key + "'; expected one of: " + kOptionKeys);
  }
  if (c.min_demo_length > c.max_demo_length)
    throw InputError("setting '" + setting + "': min_demo_length must not exceed max_demo_length");
  return c;
}

json VpamConfig::to_json() const {
  json j = dataset_json();
  j["obstacles"] = obstacles;
  j["horizon"] = horizon;
  j["goal_radius"] = goal_radius;
  j["start_noise"] = start_noise;
  j["reward_goal"] = reward_goal;
  j["reward_death"] = reward_death;
  j["obstacle"] = {{"probability", obstacle.probability},
                   {"max_count", obstacle.max_count},
                   {"length", {obstacle.length_min, obstacle.length_max}},
                   {"protrude", obstacle.protrude},
                   {"reach", obstacle.reach},
                   {"blocking_share", obstacle.blocking_share},
                   {"cooldown", obstacle.cooldown},
                   {"min_start_distance", obstacle.min_start_distance},
                   {"clearance", obstacle.clearance},
                   {"min_gap", obstacle.min_gap}};
  return j;
}

json VpamConfig::dataset_json() const {
  return {{"multi_map", multi_map},
          {"coords", coords},
          {"ray_length", ray_length},
          {"diagonal", diagonal == DiagonalRays::kScaled ? "scaled" : "equal"},
          {"collinear_rays", collinear_rays_block ? "block" : "pass"},
          {"maze", to_string(maze)},
          {"demo_length", {min_demo_length, max_demo_length}},
          {"train_maps", multi_map ? train_maps : 1},
          {"new_maps", multi_map ? new_maps : 0},
          {"val_maps", multi_map ? val_maps : 0},
          {"demos_per_map", multi_map ? demos_per_map : 0},
          {"val_demos_per_map", multi_map ? val_demos_per_map : 0},
          {"seen_share", seen_share}};
}

json maps_to_json(const std::vector<Segment>& walls, uint64_t seed, MazeAlgorithm algorithm) {
  json w = json::array();
  for (const Segment& s : walls) w.push_back({s.x0, s.y0, s.x1, s.y1});
  return {{"seed", seed}, {"generator", to_string(algorithm)}, {"walls", w}};
}

std::shared_ptr<const MapSet> maps_from_json(const json& worlds, const std::string& source) {
  auto maps = std::make_shared<MapSet>();
  if (!worlds.is_array() || worlds.empty())
    throw InputError("dataset '" + source + "': field 'worlds' must be a non-empty array of maps");
  for (size_t m = 0; m < worlds.size(); ++m) {
    const std::string where = "dataset '" + source + "': field 'worlds[" + std::to_string(m) + "].walls'";
    if (!worlds[m].is_object() || !worlds[m].contains("walls") || !worlds[m]["walls"].is_array())
      throw InputError(where + " is missing or not an array");
    std::vector<Segment> walls;
    for (const json& s : worlds[m]["walls"]) {
      if (!s.is_array() || s.size() != 4 || !s[0].is_number() || !s[1].is_number() || !s[2].is_number() ||
          !s[3].is_number())
        throw InputError(where + " must hold [x0, y0, x1, y1] segments");
      const Segment seg{s[0].get<double>(), s[1].get<double>(), s[2].get<double>(), s[3].get<double>()};
      for (double v : {seg.x0, seg.y0, seg.x1, seg.y1})
        if (!std::isfinite(v) || std::abs(v) > 100) throw InputError(where + " has a coordinate outside [-100, 100]");
      if (seg.x0 == seg.x1 && seg.y0 == seg.y1) throw InputError(where + " has a zero-length segment");
      walls.push_back(seg);
    }
    maps->push_back(std::move(walls));
  }
  return maps;
}

VpamEnv::VpamEnv(VpamConfig config, std::shared_ptr<const MapSet> maps)
    : config_(std::move(config)), maps_(std::move(maps)), obs_(config_.obs_dim()) {
  static const char* kRayNames[kNumRays] = {"ray_up",      "ray_down",     "ray_left",      "ray_right",
                                            "ray_up_left", "ray_up_right", "ray_down_left", "ray_down_right"};
  for (int r = 0; r < kNumRays; ++r) {
    const bool diag = kRayDir[r][0] && kRayDir[r][1];
    obs_space_.low.push_back(0.0f);
    obs_space_.high.push_back(static_cast<float>(diag ? config_.diagonal_length() : config_.ray_length));
    obs_space_.names.push_back(std::string(kRayNames[r]) + " [world units]");
  }
  if (config_.coords) {
    for (const char* n : {"x [world units]", "y [world units]"}) {
      obs_space_.low.push_back(-static_cast<float>(Maze::kHalf));
      obs_space_.high.push_back(static_cast<float>(Maze::kHalf));
      obs_space_.names.push_back(n);
    }
  }
  act_space_ = Box{{-1.0f, -1.0f}, {1.0f, 1.0f}, {"dx [world units / step]", "dy [world units / step]"}};
  result_.obs = obs_.data();
}

void VpamEnv::use_map(int map) {
  if (map == map_) return;
  if (map < 0 || map >= static_cast<int>(maps_->size()))
    throw InputError("demo refers to map " + std::to_string(map) + " but the dataset has " +
                     std::to_string(maps_->size()) + " maps");
  if (map_cache_.size() != maps_->size()) map_cache_.resize(maps_->size());
  if (map_ >= 0 && !world().obstacles().empty()) world_mut().set_obstacles({});
  auto& slot = map_cache_[static_cast<size_t>(map)];
  if (!slot) {
    slot = std::make_unique<MapCache>();
    slot->world = std::make_unique<World>();
    slot->world->set_walls((*maps_)[static_cast<size_t>(map)]);
  }
  map_ = map;
}

void VpamEnv::observe(double x, double y, float* out) const {
  world().rays(x, y, config_.ray_length, config_.diagonal_length(), out, config_.collinear_rays_block);
  if (config_.coords) {
    out[kNumRays] = static_cast<float>(x);
    out[kNumRays + 1] = static_cast<float>(y);
  }
}

const float* VpamEnv::reset(const EpisodeSpec& spec) {
  const Demo* demo = spec.demo;
  if (!demo || demo->length <= 0 || demo->sim_states.size() != 2 * static_cast<size_t>(demo->length) ||
      demo->variant.params.size() != 2)
    throw InputError("vpam: an episode needs a demo with T x 2 sim states and a goal (2 params)");
  if (spec.start_step < 0 || spec.start_step >= demo->length)
    throw InputError("vpam: start_step " + std::to_string(spec.start_step) + " outside the demo's 0.." +
                     std::to_string(demo->length - 1));
  use_map(demo->variant.world);
  Rng rng(spec.seed);
  const double* s0 = demo->sim_states.data() + 2 * spec.start_step;
  const double noise = spec.start_noise < 0 ? config_.start_noise : spec.start_noise;
  x_ = s0[0] + rng.uniform(-noise, noise);
  y_ = s0[1] + rng.uniform(-noise, noise);
  goal_[0] = demo->variant.params[0];
  goal_[1] = demo->variant.params[1];
  stats_ = PlacementStats{};
  obstacle_steps_.clear();
  std::vector<Rect> obstacles;
  if (config_.obstacles && spec.disturb && config_.obstacle.probability > 0) {
    auto& slot = *map_cache_[static_cast<size_t>(map_)];
    if (!slot.placer) slot.placer = std::make_unique<ObstaclePlacer>(slot.world->walls());
    const double start[2] = {x_, y_};
    obstacles = slot.placer->place(demo->sim_states.data(), demo->actions.data(), demo->length, start, goal_,
                                   config_.obstacle, rng, &stats_, &obstacle_steps_);
  }
  if (!obstacles.empty() || !world().obstacles().empty()) world_mut().set_obstacles(obstacles);
  t_ = 0;
  observe(x_, y_, obs_.data());
  result_ = StepResult{};
  result_.obs = obs_.data();
  result_.info.disturbances = disturbances();
  return obs_.data();
}

const StepResult& VpamEnv::step(const float* action) {
  double dx = static_cast<double>(action[0]), dy = static_cast<double>(action[1]);
  if (!std::isfinite(dx) || !std::isfinite(dy)) throw std::runtime_error("vpam: the learner sent a non-finite action");
  dx = std::clamp(dx, -1.0, 1.0);
  dy = std::clamp(dy, -1.0, 1.0);
  ++t_;
  result_.reward = 0.0;
  result_.terminated = result_.truncated = false;
  result_.info.success = result_.info.failure = false;
  const double f = world().first_contact(x_, y_, x_ + dx, y_ + dy);
  if (f <= 1.0) {
    // Contact kills the agent; it stops where it touched.
    x_ += f * dx;
    y_ += f * dy;
    result_.terminated = true;
    result_.info.failure = true;
    result_.reward = config_.reward_death;
  } else {
    x_ += dx;
    y_ += dy;
    if (std::hypot(x_ - goal_[0], y_ - goal_[1]) <= config_.goal_radius) {
      result_.terminated = true;
      result_.info.success = true;
      result_.reward = config_.reward_goal;
    }
  }
  if (!result_.terminated && t_ >= config_.horizon) result_.truncated = true;
  observe(x_, y_, obs_.data());
  return result_;
}

}  // namespace osil::vpam
