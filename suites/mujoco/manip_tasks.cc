// SPDX-License-Identifier: MIT
// The manipulation suite's tasks (the DDT paper's "complex planning" family, App. E.2): grasp a blocked target,
// stack three cubes, collect three cubes into an area, on a 70 x 50 cm desk with the project's mocap gripper. The
// authors' environment is not public; every number the paper does not pin is chosen here and listed in
// docs/suites/manipulation.md. Frames: world, metres; the desk top is z = 0 and its centre the origin.
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "suites/core/error.h"
#include "suites/mujoco/mj_tasks.h"

namespace osil::mujoco {
namespace {

enum class Kind { kGrasp, kStack, kCollect };

constexpr double kActionScale = 0.02;               // [m per unit action per env step]
constexpr int kFrameSkip = 10;                      // 10 x 2.5 ms = 25 ms per env step: at most 0.8 m/s
constexpr double kDeskHalf[2] = {0.35, 0.25};       // [m] the paper's 70 x 50 cm workspace
constexpr double kHandStart[3] = {-0.30, 0, 0.15};  // [m] above the desk's -x end, where an arm's base would be
constexpr double kMocapLow[3] = {-0.40, -0.30, 0.0}, kMocapHigh[3] = {0.40, 0.30, 0.30};
constexpr double kCubeHalf = 0.02;  // [m]
constexpr double kRestZ = kCubeHalf;
constexpr double kFellZ = -0.05;  // [m] an object centre below this has fallen off the desk
constexpr int kObjectSlots = 4;   // objects in the observation; tasks with fewer leave the last slots at zero
constexpr size_t kObsDim = 3 + 3 * kObjectSlots + 2;
// Finger servo targets [m of closing travel]: open is the joint's lower limit, closed presses a 4 cm cube with
// 400 N/m x 5 cm = 20 N per finger (the servos of mw_actuators.xml).
constexpr double kOpenTravel = -0.01, kClosedTravel = 0.08;
// The open fingers' boxes relative to the hand frame [m]: x half-width, y from the centre, z from the hand origin.
constexpr double kFingerHalfX = 0.01, kFingerInnerY = 0.05, kFingerOuterY = 0.07, kFingerLowZ = -0.015,
                 kFingerHighZ = 0.045;
constexpr double kSafeZ = 0.10;       // [m] hand height at which the open fingers clear every cube on the desk
constexpr double kAreaHalf = 0.07;    // [m] collect: the 14 x 14 cm area
constexpr double kGoalRadius = 0.03;  // [m] grasp: target centre to the goal point
constexpr double kStackXy = 0.02;     // [m] stack: a cube's centre over the one below
constexpr double kStackDz = 0.005;    // [m] stack: tolerance on the 4 cm step between levels

struct Aabb {
  double lo[3], hi[3];
};
bool overlap(const Aabb& a, const Aabb& b) {
  for (int i = 0; i < 3; ++i)
    if (a.hi[i] <= b.lo[i] || b.hi[i] <= a.lo[i]) return false;
  return true;
}
Aabb cube_box(double x, double y, double margin = 0) {
  return {{x - kCubeHalf - margin, y - kCubeHalf - margin, 0},
          {x + kCubeHalf + margin, y + kCubeHalf + margin, 2 * kCubeHalf + margin}};
}
/// The two open fingers' boxes with the hand frame at (x, y, z).
std::array<Aabb, 2> finger_boxes(double x, double y, double z) {
  std::array<Aabb, 2> f;
  for (int side = 0; side < 2; ++side) {
    const double s = side == 0 ? 1 : -1;
    const double y0 = y + s * kFingerInnerY, y1 = y + s * kFingerOuterY;
    f[side] = {{x - kFingerHalfX, std::min(y0, y1), z + kFingerLowZ},
               {x + kFingerHalfX, std::max(y0, y1), z + kFingerHighZ}};
  }
  return f;
}
bool fingers_hit(double x, double y, double z, const Aabb& box) {
  for (const Aabb& f : finger_boxes(x, y, z))
    if (overlap(f, box)) return true;
  return false;
}

/// Whether the hand moving in a straight line from `from` to `to` with open fingers sweeps through `box`.
bool straight_line_hits(const double* from, const double* to, const Aabb& box) {
  constexpr int kSamples = 200;  // 1.5 mm apart on a 30 cm path: finer than the 4 cm cube
  for (int i = 0; i <= kSamples; ++i) {
    const double u = static_cast<double>(i) / kSamples;
    if (fingers_hit(from[0] + u * (to[0] - from[0]), from[1] + u * (to[1] - from[1]), from[2] + u * (to[2] - from[2]),
                    box))
      return true;
  }
  return false;
}

struct KindInfo {
  const char* name;
  const char* model;
  int objects;
  int params;
  int horizon;
};

KindInfo info(Kind k) {
  switch (k) {
    case Kind::kGrasp:                              // target x, y; blockers 1-3 x, y; goal x, y, z
      return {"grasp", "manip_grasp", 4, 11, 100};  // horizons: 1.25 x the longest of 360 expert demos
    case Kind::kStack:  // cubes 0-2 x, y; stacking order (a permutation index: base, middle, top)
      return {"stack", "manip_stack", 3, 7, 250};
    case Kind::kCollect:  // cubes 0-2 x, y; area centre x, y
      return {"collect", "manip_collect", 3, 8, 300};
  }
  return {};
}

// Stacking orders: {base, middle, top} for each permutation index.
constexpr int kOrders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};

/// Collect: where the expert puts the k-th cube it carries, relative to the area centre [m]. Two on the area's -y
/// half 7 cm apart, one on its +y half, so the open fingers (along y) never reach a cube already placed.
constexpr double kCollectSlots[3][2] = {{-0.035, -0.03}, {0.035, -0.03}, {0.0, 0.035}};

class ManipulationTask : public MjTask {
 public:
  ManipulationTask(Kind kind, const TaskOptions& o)
      : MjTask(def(kind, o)), kind_(kind), k_(info(kind)), shift_(std::max(0.0, o.shift)) {
    const mjModel& m = *bundled_model(k_.model);
    hand_ = object_id(m, mjOBJ_BODY, "hand");
    finger_l_ = object_id(m, mjOBJ_BODY, "finger_l");
    finger_r_ = object_id(m, mjOBJ_BODY, "finger_r");
    finger_geoms_[0] = object_id(m, mjOBJ_GEOM, "finger_l");
    finger_geoms_[1] = object_id(m, mjOBJ_GEOM, "finger_r");
    hand_mocap_ = m.body_mocapid[object_id(m, mjOBJ_BODY, "mocap")];
    hand_qpos_ = m.jnt_qposadr[object_id(m, mjOBJ_JOINT, "hand")];
    for (int i = 0; i < k_.objects; ++i) {
      const std::string name = "object" + std::to_string(i);
      objects_[i] = object_id(m, mjOBJ_BODY, name.c_str());
      object_geoms_[i] = object_id(m, mjOBJ_GEOM, name.c_str());
      object_qpos_[i] = m.jnt_qposadr[object_id(m, mjOBJ_JOINT, name.c_str())];
    }
    if (kind == Kind::kGrasp) marker_mocap_ = m.body_mocapid[object_id(m, mjOBJ_BODY, "goal")];
    if (kind == Kind::kCollect) marker_mocap_ = m.body_mocapid[object_id(m, mjOBJ_BODY, "area")];
  }

  static MjTaskDef def(Kind kind, const TaskOptions& o) {
    const KindInfo k = info(kind);
    MjTaskDef d;
    d.name = k.name;
    d.model = k.model;
    d.frame_skip = kFrameSkip;
    d.horizon = o.horizon > 0 ? o.horizon : k.horizon;
    std::vector<std::string> names = {"gripper x [m]", "gripper y [m]", "gripper z [m]"};
    for (int i = 0; i < kObjectSlots; ++i) {
      const std::string what =
          kind == Kind::kGrasp ? (i == 0 ? "target" : "blocker " + std::to_string(i)) : "cube " + std::to_string(i);
      for (const char* c : {"x", "y", "z"})
        names.push_back(what + " " + c + " [m]" + (i < k.objects ? "" : " (no such object: 0)"));
    }
    names.push_back("left finger y - gripper y [m]");
    names.push_back("right finger y - gripper y [m]");
    d.obs_space.low.assign(kObsDim, -INFINITY);
    d.obs_space.high.assign(kObsDim, INFINITY);
    d.obs_space.names = names;
    d.act_space.low.assign(4, -1);
    d.act_space.high.assign(4, 1);
    d.act_space.names = {"gripper dx [2 cm]", "gripper dy [2 cm]", "gripper dz [2 cm]", "fingers (> 0 opens)"};
    d.sim_dim = kObsDim;  // the whole state: the paper's state holds positions only
    d.start_noise = o.start_noise >= 0 ? o.start_noise : 0.0;
    d.start_noise_unit = "m, uniform per gripper coordinate";
    d.terminate_on_success = true;
    return d;
  }

  std::vector<double> sample_variant(Rng& rng) const override {
    constexpr int kMaxDraws = 100000;  // the constraints leave most of the space free; this bounds a bug
    for (int draw = 0; draw < kMaxDraws; ++draw) {
      std::vector<double> p = draw_variant(rng);
      if (valid_variant(p)) return p;
    }
    throw std::logic_error(std::string("manipulation/") + k_.name + ": no valid variant in " +
                           std::to_string(kMaxDraws) + " draws");
  }

  /// Whether a variant meets its generator's constraints (tests check every dataset variant with it).
  bool valid_variant(const std::vector<double>& p) const {
    const int n = k_.objects;
    for (int i = 0; i < n; ++i) {
      if (std::abs(p[2 * i]) > kDeskHalf[0] - 0.06 || std::abs(p[2 * i + 1]) > kDeskHalf[1] - 0.06) return false;
      for (int j = 0; j < i; ++j)
        if (std::hypot(p[2 * i] - p[2 * j], p[2 * i + 1] - p[2 * j + 1]) < min_separation()) return false;
    }
    if (kind_ == Kind::kGrasp) {
      // The open fingers descend onto the target between the blockers (kept 1 cm clear of them) ...
      for (int b = 1; b < n; ++b)
        if (fingers_hit(p[0], p[1], kRestZ, cube_box(p[2 * b], p[2 * b + 1], 0.01))) return false;
      // ... while the straight approach from the start to the grasp collides with at least one of them.
      const double grasp[3] = {p[0], p[1], kRestZ};
      bool blocked = false;
      for (int b = 1; b < n && !blocked; ++b)
        blocked = straight_line_hits(kHandStart, grasp, cube_box(p[2 * b], p[2 * b + 1]));
      return blocked;
    }
    if (kind_ == Kind::kStack) {
      // Every cube can be grasped with the open fingers clear of the others.
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          if (i != j && fingers_hit(p[2 * i], p[2 * i + 1], kRestZ, cube_box(p[2 * j], p[2 * j + 1], 0.01)))
            return false;
      return true;
    }
    // Collect: no cube starts in the area or within 2 cm of it, and every cube can be grasped clear of the others.
    const double ax = p[6], ay = p[7];
    if (std::abs(ax) > kDeskHalf[0] - kAreaHalf - 0.03 || std::abs(ay) > kDeskHalf[1] - kAreaHalf - 0.03) return false;
    for (int i = 0; i < n; ++i) {
      if (std::abs(p[2 * i] - ax) < kAreaHalf + kCubeHalf + 0.02 &&
          std::abs(p[2 * i + 1] - ay) < kAreaHalf + kCubeHalf + 0.02)
        return false;
      for (int j = 0; j < n; ++j)
        if (i != j && fingers_hit(p[2 * i], p[2 * i + 1], kRestZ, cube_box(p[2 * j], p[2 * j + 1], 0.01))) return false;
    }
    return true;
  }

  double min_separation() const { return kind_ == Kind::kGrasp ? 0.065 : 0.08; }  // [m] centre to centre

  std::vector<double> draw_variant(Rng& rng) const {
    const double xr = kDeskHalf[0] - 0.06, yr = kDeskHalf[1] - 0.06;
    std::vector<double> p;
    if (kind_ == Kind::kGrasp) {
      // The target at least 15 cm in front of the start (in x); the first 1-3 blockers in a band 5.5-10 cm from it
      // towards the start, within 5 cm of the straight line; the rest anywhere.
      const double tx = rng.uniform(-0.12, xr), ty = rng.uniform(-0.15, 0.15);
      p = {tx, ty};
      const double ux = kHandStart[0] - tx, uy = kHandStart[1] - ty, un = std::hypot(ux, uy);
      const int on_path = 1 + static_cast<int>(rng.index(3));
      for (int b = 1; b < 4; ++b) {
        if (b <= on_path) {
          const double s = rng.uniform(0.055, 0.10), lateral = rng.uniform(-0.05, 0.05);
          p.push_back(tx + s * ux / un - lateral * uy / un);
          p.push_back(ty + s * uy / un + lateral * ux / un);
        } else {
          p.push_back(rng.uniform(-xr, xr));
          p.push_back(rng.uniform(-yr, yr));
        }
      }
      p.push_back(rng.uniform(-0.2, xr));  // goal x, y, z: a point in the air the target is carried to
      p.push_back(rng.uniform(-0.15, 0.15));
      p.push_back(rng.uniform(0.10, 0.20));
      return p;
    }
    for (int i = 0; i < k_.objects; ++i) {
      p.push_back(rng.uniform(-xr, xr));
      p.push_back(rng.uniform(-yr, yr));
    }
    if (kind_ == Kind::kStack) {
      p.push_back(static_cast<double>(rng.index(6)));
    } else {
      p.push_back(rng.uniform(-(kDeskHalf[0] - kAreaHalf - 0.03), kDeskHalf[0] - kAreaHalf - 0.03));
      p.push_back(rng.uniform(-(kDeskHalf[1] - kAreaHalf - 0.03), kDeskHalf[1] - kAreaHalf - 0.03));
    }
    return p;
  }

  void reset_to_variant(const std::vector<double>& p, Rng&, const mjModel&, mjData& d) const override {
    if (p.size() != static_cast<size_t>(k_.params))
      throw InputError(std::string("task '") + k_.name + "' got a variant with " + std::to_string(p.size()) +
                       " params; it takes " + std::to_string(k_.params));
    if (kind_ == Kind::kStack && (p[6] < 0 || p[6] > 5 || p[6] != std::floor(p[6])))
      throw InputError("task 'stack': the stacking order must be an integer in 0..5, got " + std::to_string(p[6]));
    for (int i = 0; i < 3; ++i) d.mocap_pos[3 * hand_mocap_ + i] = d.qpos[hand_qpos_ + i] = kHandStart[i];
    for (int i = 0; i < k_.objects; ++i) {
      d.qpos[object_qpos_[i]] = p[2 * i];
      d.qpos[object_qpos_[i] + 1] = p[2 * i + 1];
      d.qpos[object_qpos_[i] + 2] = kRestZ;
    }
    if (kind_ == Kind::kGrasp)
      for (int i = 0; i < 3; ++i) d.mocap_pos[3 * marker_mocap_ + i] = p[8 + i];
    if (kind_ == Kind::kCollect) d.mocap_pos[3 * marker_mocap_] = p[6], d.mocap_pos[3 * marker_mocap_ + 1] = p[7];
  }

  void perturb_start(double noise, Rng& rng, const mjModel&, mjData& d) const override {
    for (int i = 0; i < 3; ++i) {
      double& mp = d.mocap_pos[3 * hand_mocap_ + i];
      const double before = mp;
      mp = std::clamp(mp + rng.uniform(-noise, noise), kMocapLow[i], kMocapHigh[i]);
      d.qpos[hand_qpos_ + i] += mp - before;
    }
  }

  void apply_action(const float* a, const mjModel&, mjData& d) const override {
    for (int i = 0; i < 3; ++i) {
      double& mp = d.mocap_pos[3 * hand_mocap_ + i];
      mp = std::clamp(mp + kActionScale * a[i], kMocapLow[i], kMocapHigh[i]);
    }
    d.ctrl[0] = d.ctrl[1] = a[3] > 0 ? kOpenTravel : kClosedTravel;  // the paper's rule: > 0 opens, else closes
  }

  void disturb(float*, const mjModel&, mjData&, EpisodeState&) const override {}

  // The `shift=` option's unforeseen change: every object moved by one xy offset, up to shift_ per coordinate, kept
  // 6 cm inside the desk's edge, so the scene keeps its layout but is not where the demo had it. The goal point and
  // the area stay (they are the task).
  void disturb_at_reset(const mjModel&, mjData& d, EpisodeState& ep) const override {
    if (shift_ <= 0) return;
    double offset[2];
    for (int axis = 0; axis < 2; ++axis) {
      double lo = -shift_, hi = shift_;
      for (int i = 0; i < k_.objects; ++i) {
        const double c = d.qpos[object_qpos_[i] + axis], edge = kDeskHalf[axis] - 0.06;
        lo = std::max(lo, -edge - c), hi = std::min(hi, edge - c);
      }
      offset[axis] = lo < hi ? ep.rng.uniform(lo, hi) : 0.0;
    }
    for (int i = 0; i < k_.objects; ++i)
      for (int axis = 0; axis < 2; ++axis) d.qpos[object_qpos_[i] + axis] += offset[axis];
    ++ep.disturbances;
  }

  void observe(const mjModel&, const mjData& d, const EpisodeState&, float* o) const override {
    const double* hand = d.xpos + 3 * hand_;
    for (int i = 0; i < 3; ++i) o[i] = static_cast<float>(hand[i]);
    for (int s = 0; s < kObjectSlots; ++s)
      for (int i = 0; i < 3; ++i)
        o[3 + 3 * s + i] = s < k_.objects ? static_cast<float>(d.xpos[3 * objects_[s] + i]) : 0.0f;
    o[kObsDim - 2] = static_cast<float>(d.xpos[3 * finger_l_ + 1] - hand[1]);
    o[kObsDim - 1] = static_cast<float>(d.xpos[3 * finger_r_ + 1] - hand[1]);
  }

  void sim_state(const float* obs, double* out) const override {
    for (size_t i = 0; i < kObsDim; ++i) out[i] = obs[i];
  }

  /// Whether a finger touches object i in the current contacts.
  bool finger_touches(const mjData& d, int object) const {
    for (int c = 0; c < d.ncon; ++c) {
      const int g1 = d.contact[c].geom1, g2 = d.contact[c].geom2, og = object_geoms_[object];
      for (int f : finger_geoms_)
        if ((g1 == f && g2 == og) || (g2 == f && g1 == og)) return true;
    }
    return false;
  }

  bool success(const mjModel&, const mjData& d) const override {
    const auto pos = [&](int i) { return d.xpos + 3 * objects_[i]; };
    if (kind_ == Kind::kGrasp) {
      const double* goal = d.mocap_pos + 3 * marker_mocap_;
      const double* t = pos(0);
      return std::sqrt(std::pow(t[0] - goal[0], 2) + std::pow(t[1] - goal[1], 2) + std::pow(t[2] - goal[2], 2)) <=
             kGoalRadius;
    }
    for (int i = 0; i < k_.objects; ++i)
      if (finger_touches(d, i)) return false;  // standing on its own, not held
    if (kind_ == Kind::kStack) {
      int order[3] = {0, 1, 2};
      std::sort(order, order + 3, [&](int a, int b) { return pos(a)[2] < pos(b)[2]; });
      if (std::abs(pos(order[0])[2] - kRestZ) > kStackDz) return false;
      for (int level = 1; level < 3; ++level) {
        const double* lo = pos(order[level - 1]);
        const double* hi = pos(order[level]);
        if (std::hypot(hi[0] - lo[0], hi[1] - lo[1]) > kStackXy) return false;
        if (std::abs(hi[2] - lo[2] - 2 * kCubeHalf) > kStackDz) return false;
      }
      return true;
    }
    const double* area = d.mocap_pos + 3 * marker_mocap_;
    for (int i = 0; i < k_.objects; ++i) {
      const double* c = pos(i);
      if (std::abs(c[0] - area[0]) > kAreaHalf || std::abs(c[1] - area[1]) > kAreaHalf ||
          std::abs(c[2] - kRestZ) > kStackDz)
        return false;
    }
    return true;
  }

  bool failure(const mjModel&, const mjData& d) const override {
    for (int i = 0; i < k_.objects; ++i)
      if (d.xpos[3 * objects_[i] + 2] < kFellZ) return true;  // fell off the desk
    if (kind_ != Kind::kGrasp) return false;
    // Grasp: the fingers or the target touching a blocker.
    for (int c = 0; c < d.ncon; ++c) {
      const int g1 = d.contact[c].geom1, g2 = d.contact[c].geom2;
      for (int b = 1; b < k_.objects; ++b) {
        const int bg = object_geoms_[b];
        if (g1 != bg && g2 != bg) continue;
        const int other = g1 == bg ? g2 : g1;
        if (other == finger_geoms_[0] || other == finger_geoms_[1] || other == object_geoms_[0]) return true;
      }
    }
    return false;
  }

  json success_definition() const override {
    switch (kind_) {
      case Kind::kGrasp:
        return {{"name", "target_at_goal_without_touching_blockers"},
                {"threshold", kGoalRadius},
                {"unit", "m (3-D distance of the target's centre to the goal point)"},
                {"when", "any step (the episode terminates on success)"},
                {"failure", "a finger or the target touches a blocker, or an object falls off the desk"}};
      case Kind::kStack:
        return {{"name", "three_cubes_stacked_and_released"},
                {"threshold", kStackXy},
                {"unit", "m (centre over the cube below; levels 4 cm +- 5 mm apart, the lowest on the desk)"},
                {"when", "any step with no finger touching a cube (the episode terminates on success)"},
                {"failure", "an object falls off the desk"}};
      case Kind::kCollect:
        return {{"name", "every_cube_in_the_area_and_released"},
                {"threshold", kAreaHalf},
                {"unit", "m (|x|, |y| of each cube's centre from the area centre; resting on the desk)"},
                {"when", "any step with no finger touching a cube (the episode terminates on success)"},
                {"failure", "an object falls off the desk"}};
    }
    return {};
  }

  TrackedPoints tracked(const mjModel&, const mjData& d) const override {
    TrackedPoints p;
    for (int i = 0; i < 3; ++i) p.effector[i] = d.xpos[3 * hand_ + i], p.object[i] = d.xpos[3 * objects_[0] + i];
    if (kind_ == Kind::kStack) {  // the goal: the lowest cube, on which the others go
      int lowest = 0;
      for (int i = 1; i < 3; ++i)
        if (d.xpos[3 * objects_[i] + 2] < d.xpos[3 * objects_[lowest] + 2]) lowest = i;
      for (int i = 0; i < 3; ++i) p.goal[i] = d.xpos[3 * objects_[lowest] + i];
    } else {
      for (int i = 0; i < 3; ++i) p.goal[i] = d.mocap_pos[3 * marker_mocap_ + i];
    }
    return p;
  }

  json disturbance_definition() const override {
    if (shift_ > 0)
      return {{"name", "objects_shifted"},
              {"description",
               "at reset, every object moved by one xy offset drawn uniformly within +-max_m per "
               "coordinate (kept 6 cm inside the desk edge); the goal and the area stay"},
              {"max_m", shift_}};
    return {{"name", "none"},
            {"description",
             "no disturbance (the paper defines none for these tasks): the clutter and the unseen "
             "placements are the challenge"}};
  }

  std::unique_ptr<MjTask::Expert> make_expert() const override;
  std::string expert_name() const override { return std::string("manip-primitives-") + k_.name; }

  Kind kind_;
  KindInfo k_;
  double shift_;
  int hand_ = -1, finger_l_ = -1, finger_r_ = -1, finger_geoms_[2] = {-1, -1};
  int hand_mocap_ = -1, hand_qpos_ = -1, marker_mocap_ = -1;
  int objects_[kObjectSlots] = {-1, -1, -1, -1}, object_geoms_[kObjectSlots] = {-1, -1, -1, -1},
      object_qpos_[kObjectSlots] = {-1, -1, -1, -1};
};

// The demonstrator executes predefined primitives in sequence, as the paper's demos are made: move the gripper to a
// point (absolute, or relative to an object where it is when the move starts), open, close. A move commands the
// mocap target straight at its point at up to 2 cm per step and ends when the hand is within 4 mm of it; a grip
// holds the hand still for a few steps while the fingers move.
class PrimitiveExpert : public MjTask::Expert {
 public:
  explicit PrimitiveExpert(const ManipulationTask& t) : t_(t) {}

  void reset(const std::vector<double>& p) override {
    plan_.clear();
    step_ = 0, since_ = 0, open_ = true;
    const auto pick = [&](int object, double lift_z) {
      plan_.push_back(Primitive::above(object, kSafeZ));
      plan_.push_back(Primitive::at(object, 0.0));
      plan_.push_back(Primitive::grip(false));
      plan_.push_back(Primitive::above(object, lift_z));
    };
    // Put the held object (grasped `object`) with its centre at (x, y, z) or on top of `on`.
    const auto place = [&](int object, int on, double x, double y, double z, double carry_z) {
      plan_.push_back(Primitive::carry(object, on, x, y, carry_z));
      plan_.push_back(Primitive::carry(object, on, x, y, z));
      plan_.push_back(Primitive::grip(true));
      plan_.push_back(Primitive::rise(carry_z));
    };
    switch (t_.kind_) {
      case Kind::kGrasp:
        // Over the blockers, down onto the target, close, lift clear of them, carry to the goal.
        pick(0, 0.12);
        plan_.push_back(Primitive::carry(0, -1, p[8], p[9], p[10]));
        break;
      case Kind::kStack: {
        const int* order = kOrders[static_cast<int>(p[6])];
        pick(order[1], 0.14);
        place(order[1], order[0], 0, 0, 3 * kCubeHalf + 0.003, 0.14);
        pick(order[2], 0.16);
        place(order[2], order[1], 0, 0, 5 * kCubeHalf + 0.003, 0.16);
        break;
      }
      case Kind::kCollect: {
        // Nearest cube first (from the start), each to its slot in the area.
        int order[3] = {0, 1, 2};
        std::sort(order, order + 3, [&](int a, int b) {
          return std::hypot(p[2 * a] - kHandStart[0], p[2 * a + 1] - kHandStart[1]) <
                 std::hypot(p[2 * b] - kHandStart[0], p[2 * b + 1] - kHandStart[1]);
        });
        for (int k = 0; k < 3; ++k) {
          pick(order[k], kSafeZ);
          place(order[k], -1, p[6] + kCollectSlots[k][0], p[7] + kCollectSlots[k][1], kRestZ + 0.003, kSafeZ);
        }
        break;
      }
    }
  }

  void act(const mjModel&, mjData& d, float* a) override {
    const double* hand = d.xpos + 3 * t_.hand_;
    const double* mocap = d.mocap_pos + 3 * t_.hand_mocap_;
    double target[3] = {mocap[0], mocap[1], mocap[2]};
    if (step_ < plan_.size()) {
      const Primitive& p = plan_[step_];
      if (since_ == 0) begin(p, d);
      for (int i = 0; i < 3; ++i) target[i] = target_[i];
      ++since_;
      const bool reached = p.type == Primitive::kGrip
                               ? since_ >= kGripSteps
                               : std::sqrt(std::pow(hand[0] - target[0], 2) + std::pow(hand[1] - target[1], 2) +
                                           std::pow(hand[2] - target[2], 2)) < kReached;
      if (p.type == Primitive::kGrip) open_ = p.open;
      if (reached || since_ >= kMaxStepsPerPrimitive) ++step_, since_ = 0;
    }
    for (int i = 0; i < 3; ++i) a[i] = static_cast<float>(std::clamp((target[i] - mocap[i]) / kActionScale, -1.0, 1.0));
    a[3] = open_ ? 1.0f : -1.0f;
  }

 private:
  struct Primitive {
    enum Type { kAbove, kAt, kCarry, kRise, kGrip } type;
    int object = -1, on = -1;
    double x = 0, y = 0, z = 0;
    bool open = true;
    static Primitive above(int object, double z) { return {kAbove, object, -1, 0, 0, z, true}; }
    static Primitive at(int object, double dz) { return {kAt, object, -1, 0, 0, dz, true}; }
    /// Moves the held `object` to (x, y, z), or to (x, y) relative to `on` and height z when on >= 0.
    static Primitive carry(int object, int on, double x, double y, double z) {
      return {kCarry, object, on, x, y, z, true};
    }
    static Primitive rise(double z) { return {kRise, -1, -1, 0, 0, z, true}; }
    static Primitive grip(bool open) { return {kGrip, -1, -1, 0, 0, 0, open}; }
  };

  static constexpr double kReached = 0.004;  // [m]
  static constexpr int kGripSteps = 4;       // 100 ms: the servos close on a cube in about 60 ms
  static constexpr int kMaxStepsPerPrimitive = 60;

  /// Fixes the primitive's target from the scene at its start (where the objects are then).
  void begin(const Primitive& p, const mjData& d) {
    const double* hand = d.xpos + 3 * t_.hand_;
    const auto obj = [&](int i) { return d.xpos + 3 * t_.objects_[i]; };
    switch (p.type) {
      case Primitive::kAbove:
        target_[0] = obj(p.object)[0], target_[1] = obj(p.object)[1], target_[2] = p.z;
        break;
      case Primitive::kAt:
        for (int i = 0; i < 3; ++i) target_[i] = obj(p.object)[i];
        target_[2] += p.z;
        break;
      case Primitive::kCarry: {
        // The hand goes where the held object's centre should be, shifted by how the hand holds it.
        double want[3] = {p.x, p.y, p.z};
        if (p.on >= 0) want[0] += obj(p.on)[0], want[1] += obj(p.on)[1];
        for (int i = 0; i < 3; ++i) target_[i] = want[i] + hand[i] - obj(p.object)[i];
        break;
      }
      case Primitive::kRise:
        target_[0] = hand[0], target_[1] = hand[1], target_[2] = p.z;
        break;
      case Primitive::kGrip:
        for (int i = 0; i < 3; ++i) target_[i] = d.mocap_pos[3 * t_.hand_mocap_ + i];
        break;
    }
  }

  const ManipulationTask& t_;
  std::vector<Primitive> plan_;
  size_t step_ = 0;
  int since_ = 0;
  bool open_ = true;
  double target_[3] = {0, 0, 0};
};

std::unique_ptr<MjTask::Expert> ManipulationTask::make_expert() const {
  return std::make_unique<PrimitiveExpert>(*this);
}

}  // namespace

std::vector<std::string> manipulation_task_names() { return {"grasp", "stack", "collect"}; }

std::shared_ptr<const MjTask> make_manipulation_task(const std::string& name, const TaskOptions& o) {
  for (Kind k : {Kind::kGrasp, Kind::kStack, Kind::kCollect})
    if (name == info(k).name) return std::make_shared<ManipulationTask>(k, o);
  return nullptr;
}

}  // namespace osil::mujoco
