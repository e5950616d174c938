// SPDX-License-Identifier: MIT
// Meta-World-like tasks: a mocap-driven floating gripper over a table (assets/mw_*.xml), Meta-World v2's action
// and 39-value observation layout, scripted experts by phases as Meta-World's policies are built, and the paper's
// disturbances (App. E.4). Frames: world, metres; the table top is z = 0, the hand starts at (0, 0.6, 0.2).
#include <algorithm>
#include <cmath>

#include "suites/core/error.h"
#include "suites/mujoco/mj_tasks.h"

namespace osil::mujoco {
namespace {

enum class Kind { kShelfPlace, kPegInsertSide, kPickPlaceHole, kSweep };

constexpr double kActionScale = 0.01;  // [m per unit action per env step], Meta-World's 1/100
// Finger servo target [m of closing travel] = kFingerMid + kFingerHalf * effort: fully open (-0.01) at -1, 3 cm
// past full closure (0.05) at +1, so a closed empty grip presses the pads together with 12 N (a stiff paddle for
// sweeping) and a grasped 3-4 cm object is held with 14-16 N.
constexpr double kFingerMid = 0.035, kFingerHalf = 0.045;
constexpr double kFingerSpan = 0.1;  // [m] open finger gap; the opening observation is gap / 0.1
constexpr double kHandStart[3] = {0, 0.6, 0.2};
constexpr double kMocapLow[3] = {-0.55, 0.35, 0.0}, kMocapHigh[3] = {0.6, 1.0, 0.5};
constexpr size_t kFrame = 18;  // one frame block of the observation: hand 3, opening 1, object 1 pos+quat 7, object 2 7
constexpr double kShelfBoardTop = 0.28;  // [m] above the shelf base
constexpr double kHoleHeight = 0.13;     // [m] peg hole centre above the block base
constexpr double kPegLineUp = 0.10;      // [m] where the expert lines the head up, in front of the target
constexpr double kSweepGoalX = 0.5;      // [m]
constexpr double kSweepGoalZ = 0.01;     // [m] Meta-World's goal height, 1 cm below the cube's centre at rest
constexpr double kDropLanded = 0.001;    // [m] above rest: the drop is over
constexpr double kRandomActionP = 0.5;   // the paper's probability per step (App. E.4); the authors' code uses 0.6

struct KindInfo {
  const char* name;
  const char* model;
  double object_rest_z;   // [m] object centre at rest on its support
  double object_width;    // [m] across the fingers when grasped
  double success_radius;  // [m]
  // [m] rise above rest that triggers the drop: the authors' drop policies fire at obs z >= 0.021 from 0.02 (shelf,
  // hole) and at a grasp-site rise of 5 mm (peg).
  double drop_lift;
  // The object quaternion's order in the observation: Meta-World v2 writes scipy's (x, y, z, w) for shelf-place and
  // peg-insert-side and MuJoCo's (w, x, y, z) for the others.
  bool quat_xyzw;
};

KindInfo info(Kind k, const std::string& sweep_style = "carry") {
  switch (k) {
    case Kind::kShelfPlace:
      return {"shelf-place", "mw_shelf_place", 0.02, 0.04, 0.07, 0.001, true};
    case Kind::kPegInsertSide:
      return {"peg-insert-side", "mw_peg_insert_side", 0.015, 0.03, 0.07, 0.005, true};
    case Kind::kPickPlaceHole:
      return {"pick-place-hole", "mw_pick_place_hole", 0.02, 0.04, 0.07, 0.001, false};
    case Kind::kSweep:
      if (sweep_style == "push") return {"sweep", "mw_sweep_push", 0.01, 0.04, 0.05, 0, false};
      return {"sweep", "mw_sweep", 0.02, 0.04, 0.05, 0, false};
  }
  return {};
}

double norm3(const double* a, const double* b, const double w[3] = nullptr) {
  double s = 0;
  for (int i = 0; i < 3; ++i) s += std::pow((a[i] - b[i]) * (w ? w[i] : 1.0), 2);
  return std::sqrt(s);
}

class MetaWorldTask : public MjTask {
 public:
  MetaWorldTask(Kind kind, const TaskOptions& o)
      : MjTask(def(kind, o)),
        kind_(kind),
        k_(info(kind, o.sweep_style)),
        push_sweep_(kind == Kind::kSweep && o.sweep_style == "push"),
        random_action_max_(o.random_action_max),
        random_action_p_(o.random_action_p >= 0 ? o.random_action_p : kRandomActionP) {
    const mjModel& m = *bundled_model(k_.model);
    hand_ = object_id(m, mjOBJ_BODY, "hand");
    finger_l_ = object_id(m, mjOBJ_BODY, "finger_l");
    finger_r_ = object_id(m, mjOBJ_BODY, "finger_r");
    object_ = object_id(m, mjOBJ_BODY, "object");
    hand_mocap_ = m.body_mocapid[object_id(m, mjOBJ_BODY, "mocap")];
    goal_mocap_ = m.body_mocapid[object_id(m, mjOBJ_BODY, "goal")];
    hand_qpos_ = m.jnt_qposadr[object_id(m, mjOBJ_JOINT, "hand")];
    object_qpos_ = m.jnt_qposadr[object_id(m, mjOBJ_JOINT, "object")];
    object_free_ = m.jnt_type[object_id(m, mjOBJ_JOINT, "object")] == mjJNT_FREE;
    fingers_qpos_[0] = m.jnt_qposadr[object_id(m, mjOBJ_JOINT, "finger_l")];
    fingers_qpos_[1] = m.jnt_qposadr[object_id(m, mjOBJ_JOINT, "finger_r")];
    if (kind == Kind::kShelfPlace) fixture_mocap_ = m.body_mocapid[object_id(m, mjOBJ_BODY, "shelf")];
    if (kind == Kind::kPegInsertSide) {
      fixture_mocap_ = m.body_mocapid[object_id(m, mjOBJ_BODY, "box")];
      peg_head_ = object_id(m, mjOBJ_SITE, "peg_head");
    }
  }

  static MjTaskDef def(Kind kind, const TaskOptions& o) {
    if (kind == Kind::kSweep && !o.sweep_style.empty() && o.sweep_style != "carry" && o.sweep_style != "push")
      throw InputError("sweep style '" + o.sweep_style + "' is unknown; expected carry or push");
    const KindInfo k = info(kind, o.sweep_style);
    MjTaskDef d;
    d.name = k.name;
    d.model = k.model;
    d.frame_skip = 5;                             // 5 x 2.5 ms = 12.5 ms per env step
    d.horizon = o.horizon > 0 ? o.horizon : 150;  // the authors' TimeLimit; Meta-World's max_path_length is 500
    std::vector<std::string> names;
    for (const char* when : {"", "previous "}) {
      for (const char* c : {"x", "y", "z"}) names.push_back(std::string(when) + "hand " + c + " [m]");
      names.push_back(std::string(when) + "gripper opening [gap / 0.1 m]");
      for (int obj = 1; obj <= 2; ++obj) {
        const std::string p = std::string(when) + "object " + std::to_string(obj) + " ";
        for (const char* c : {"x [m]", "y [m]", "z [m]"}) names.push_back(p + c);
        for (const char* c : k.quat_xyzw ? std::vector<const char*>{"quat x", "quat y", "quat z", "quat w"}
                                         : std::vector<const char*>{"quat w", "quat x", "quat y", "quat z"})
          names.push_back(p + c);
      }
    }
    for (const char* c : {"x", "y", "z"})
      names.push_back(std::string("goal ") + c + " [m] (zeroed: partially observable)");
    d.obs_space.low.assign(39, -INFINITY);
    d.obs_space.high.assign(39, INFINITY);
    d.obs_space.names = names;
    d.act_space.low.assign(4, -1);
    d.act_space.high.assign(4, 1);
    d.act_space.names = {"hand dx [cm]", "hand dy [cm]", "hand dz [cm]", "gripper effort (+1 closes)"};
    d.sim_dim = kFrame;                                        // the authors' OSIL reward reads dims 0-17
    d.start_noise = o.start_noise >= 0 ? o.start_noise : 0.0;  // the authors start exactly at the demo state
    d.start_noise_unit = "m, uniform per hand coordinate";
    d.terminate_on_success = true;
    return d;
  }

  std::vector<double> sample_variant(Rng& rng) const override {
    switch (kind_) {
      case Kind::kShelfPlace:  // object x, y; shelf x, y
        return {rng.uniform(-0.1, 0.1), rng.uniform(0.5, 0.6), rng.uniform(-0.1, 0.1), rng.uniform(0.8, 0.9)};
      case Kind::kPegInsertSide:  // peg x, y; block x, y
        return {rng.uniform(0.0, 0.2), rng.uniform(0.5, 0.7), rng.uniform(-0.35, -0.25), rng.uniform(0.4, 0.7)};
      case Kind::kPickPlaceHole:  // goal x, y, z (the object starts in the hole)
        return {rng.uniform(-0.1, 0.1), rng.uniform(0.5, 0.6), rng.uniform(0.15, 0.3)};
      case Kind::kSweep:  // object x, y (the goal shares its y: Meta-World v2 sets _target_pos[1] = obj_pos[1])
        return {rng.uniform(-0.1, 0.1), rng.uniform(0.6, 0.7)};
    }
    return {};
  }

  void reset_to_variant(const std::vector<double>& p, Rng&, const mjModel& m, mjData& d) const override {
    if (p.size() != (kind_ == Kind::kPickPlaceHole ? 3u : kind_ == Kind::kSweep ? 2u : 4u))
      throw InputError(std::string("task '") + k_.name + "' got a variant with " + std::to_string(p.size()) +
                       " params");
    for (int i = 0; i < 3; ++i) d.mocap_pos[3 * hand_mocap_ + i] = d.qpos[hand_qpos_ + i] = kHandStart[i];
    double obj[3] = {0, 0.75, k_.object_rest_z}, goal[3] = {0, 0, 0};
    switch (kind_) {
      case Kind::kShelfPlace:
        obj[0] = p[0], obj[1] = p[1];
        set_fixture(d, p[2], p[3]);
        goal[0] = p[2], goal[1] = p[3], goal[2] = kShelfBoardTop + k_.object_rest_z;
        break;
      case Kind::kPegInsertSide:
        obj[0] = p[0], obj[1] = p[1];
        set_fixture(d, p[2], p[3]);
        goal[0] = p[2] + 0.03, goal[1] = p[3], goal[2] = kHoleHeight;
        break;
      case Kind::kPickPlaceHole:
        goal[0] = p[0], goal[1] = p[1], goal[2] = p[2];
        break;
      case Kind::kSweep:
        obj[0] = p[0], obj[1] = p[1];
        goal[0] = kSweepGoalX, goal[1] = p[1], goal[2] = kSweepGoalZ;
        break;
    }
    // A free object takes its position in qpos directly; the planar puck's x, y slides start at the world origin.
    for (int i = 0; i < (object_free_ ? 3 : 2); ++i) d.qpos[object_qpos_ + i] = obj[i];
    for (int i = 0; i < 3; ++i) d.mocap_pos[3 * goal_mocap_ + i] = goal[i];
  }

  void perturb_start(double noise, Rng& rng, const mjModel&, mjData& d) const override {
    for (int i = 0; i < 3; ++i) {
      const double delta = rng.uniform(-noise, noise);
      double& mp = d.mocap_pos[3 * hand_mocap_ + i];
      const double before = mp;
      mp = std::clamp(mp + delta, kMocapLow[i], kMocapHigh[i]);
      d.qpos[hand_qpos_ + i] += mp - before;
    }
  }

  void apply_action(const float* a, const mjModel&, mjData& d) const override {
    for (int i = 0; i < 3; ++i) {
      double& mp = d.mocap_pos[3 * hand_mocap_ + i];
      mp = std::clamp(mp + kActionScale * a[i], kMocapLow[i], kMocapHigh[i]);
    }
    d.ctrl[0] = d.ctrl[1] = kFingerMid + kFingerHalf * a[3];
  }

  void disturb(float* a, const mjModel&, mjData& d, EpisodeState& ep) const override {
    if (kind_ == Kind::kSweep) {
      // Sudden random action: with probability p per step the hand's xyz command is replaced (paper App. E.4),
      // for the whole episode (so do the authors: their try_threshold only marks an episode for statistics).
      if (random_action_max_ >= 0 && ep.disturbances >= random_action_max_) return;
      if (ep.rng.bernoulli(random_action_p_)) {
        for (int i = 0; i < 3; ++i) a[i] = static_cast<float>(ep.rng.uniform(-1, 1));
        ++ep.disturbances;
      }
      return;
    }
    // Drop the object once: after it rose drop_lift with the gripper not fully open (the authors' condition, so a
    // bump does not count as a lift), force the gripper open until it is back at its rest height (or 25 steps
    // passed). A later trigger (2 cm) let the peg fall over inside the hole, where no top grasp can pick it up again.
    const double z = d.xpos[3 * object_ + 2];
    if (ep.phase == 0 && z > k_.object_rest_z + k_.drop_lift && opening(d) <= 0.98) {
      ep.phase = 1;
      ep.phase_since = ep.t;
      ++ep.disturbances;
    }
    if (ep.phase == 1) {
      a[3] = -1;
      if (z < k_.object_rest_z + kDropLanded || ep.t - ep.phase_since >= 25) {
        ep.phase = 2;
        ep.phase_since = ep.t;
      }
    }
  }

  double opening(const mjData& d) const {
    const double gap = d.xpos[3 * finger_l_ + 1] - d.xpos[3 * finger_r_ + 1];
    return std::clamp(gap / kFingerSpan, 0.0, 1.0);
  }

  void frame(const mjData& d, float* f) const {
    for (int i = 0; i < 3; ++i) f[i] = static_cast<float>(d.xpos[3 * hand_ + i]);
    f[3] = static_cast<float>(opening(d));
    for (int i = 0; i < 3; ++i) f[4 + i] = static_cast<float>(d.xpos[3 * object_ + i]);
    const double* q = d.xquat + 4 * object_;  // MuJoCo's (w, x, y, z)
    for (int i = 0; i < 4; ++i) f[7 + i] = static_cast<float>(k_.quat_xyzw ? q[(i + 1) % 4] : q[i]);
    for (int i = 11; i < 18; ++i) f[i] = 0;  // no second object
  }

  void begin_episode(const mjModel&, const mjData& d, EpisodeState& ep) const override {
    // The previous-frame block starts as a copy of the first frame (current Farama Meta-World; v2.0.0 leaked the
    // last episode's frame, the authors zero it): see docs/fidelity.md.
    ep.memory.assign(kFrame, 0.0f);
    frame(d, ep.memory.data());
  }

  void observe(const mjModel&, const mjData& d, const EpisodeState& ep, float* o) const override {
    frame(d, o);
    for (size_t i = 0; i < kFrame; ++i) o[kFrame + i] = ep.memory[i];
    o[36] = o[37] = o[38] = 0;  // goal hidden
  }

  void end_step(const mjModel&, const mjData& d, EpisodeState& ep) const override { frame(d, ep.memory.data()); }

  void sim_state(const float* obs, double* out) const override {
    for (size_t i = 0; i < kFrame; ++i) out[i] = obs[i];
  }

  double goal_distance(const mjData& d) const {
    const double* goal = d.mocap_pos + 3 * goal_mocap_;
    if (kind_ == Kind::kPegInsertSide) {
      static const double w[3] = {1, 2, 2};
      return norm3(d.site_xpos + 3 * peg_head_, goal, w);
    }
    return norm3(d.xpos + 3 * object_, goal);
  }
  bool success(const mjModel&, const mjData& d) const override { return goal_distance(d) <= k_.success_radius; }
  json success_definition() const override {
    json j = {{"name", kind_ == Kind::kPegInsertSide ? "peg_head_in_hole" : "object_at_goal"},
              {"threshold", k_.success_radius},
              {"unit", kind_ == Kind::kPegInsertSide ? "m, |(head - target) * (1, 2, 2)|" : "m (3-D distance)"},
              {"when", "any step (the episode terminates on success)"}};
    return j;
  }

  TrackedPoints tracked(const mjModel&, const mjData& d) const override {
    TrackedPoints p;
    for (int i = 0; i < 3; ++i)
      p.effector[i] = d.xpos[3 * hand_ + i], p.object[i] = d.xpos[3 * object_ + i],
      p.goal[i] = d.mocap_pos[3 * goal_mocap_ + i];
    return p;
  }

  json disturbance_definition() const override {
    if (kind_ == Kind::kSweep)
      return {{"name", "sudden_random_action"},
              {"description", "each step, with probability p, the hand's xyz command is replaced by U(-1, 1)^3"},
              {"probability", random_action_p_},
              {"max_per_episode", random_action_max_ < 0 ? json(nullptr) : json(random_action_max_)}};
    return {{"name", "drop_object"},
            {"description",
             "once, after the object rose lift_m above its rest height with the gripper not fully open, the gripper "
             "is forced open until the object is back within 1 mm of that height or 25 steps passed"},
            {"lift_m", k_.drop_lift}};
  }

  std::unique_ptr<MjTask::Expert> make_expert() const override;
  std::string expert_name() const override {
    return std::string("mw-phases-") + k_.name + (push_sweep_ ? "-push" : "");
  }
  int expert_version() const override { return 2; }  // 2: Meta-World's peg block, sweep and pick-out-of-hole

  Kind kind_;
  KindInfo k_;
  bool push_sweep_;
  int random_action_max_;
  double random_action_p_;
  int hand_ = -1, finger_l_ = -1, finger_r_ = -1, object_ = -1, peg_head_ = -1;
  int hand_mocap_ = -1, goal_mocap_ = -1, fixture_mocap_ = -1;
  int hand_qpos_ = -1, object_qpos_ = -1, fingers_qpos_[2] = {-1, -1};
  bool object_free_ = true;

 private:
  void set_fixture(mjData& d, double x, double y) const {
    d.mocap_pos[3 * fixture_mocap_] = x;
    d.mocap_pos[3 * fixture_mocap_ + 1] = y;
    d.mocap_pos[3 * fixture_mocap_ + 2] = 0;
  }
};

// Scripted experts: Meta-World's recipe. Each step reads the scene, picks the phase from geometric thresholds
// (so it recovers when something goes wrong), and moves the hand proportionally towards that phase's target.
class MetaWorldExpert : public MjTask::Expert {
 public:
  explicit MetaWorldExpert(const MetaWorldTask& t) : t_(t) {}

  void act(const mjModel&, mjData& d, float* a) override {
    const double* hand = d.xpos + 3 * t_.hand_;
    const double* obj = d.xpos + 3 * t_.object_;
    const double* goal = d.mocap_pos + 3 * t_.goal_mocap_;
    const double gap = d.xpos[3 * t_.finger_l_ + 1] - d.xpos[3 * t_.finger_r_ + 1];
    double target[3] = {hand[0], hand[1], hand[2]};
    double grip = -1;
    if (t_.push_sweep_) {
      sweep(hand, obj, goal, target, grip);
    } else {
      pick_and_place(hand, obj, goal, gap, d, target, grip);
    }
    for (int i = 0; i < 3; ++i) a[i] = static_cast<float>(std::clamp(kGain * (target[i] - hand[i]), -1.0, 1.0));
    a[3] = static_cast<float>(grip);
  }

 private:
  static constexpr double kGain = 25;  // action per metre of error (Meta-World's move() uses p of 10-25)

  void pick_and_place(const double* hand, const double* obj, const double* goal, double gap, const mjData& d,
                      double* target, double& grip) {
    // Where the fingers should close on the object: its centre, or for the peg 4 cm towards its tail so the head
    // stays free to enter the hole.
    double grasp[3] = {obj[0], obj[1], obj[2] + (t_.kind_ == Kind::kPegInsertSide ? 0.005 : 0.0)};
    if (t_.kind_ == Kind::kPegInsertSide) {
      const double* R = d.xmat + 9 * t_.object_;  // the peg's long axis is its x axis
      for (int i = 0; i < 2; ++i) grasp[i] += 0.04 * R[3 * i];
    }
    const double xy = std::hypot(hand[0] - grasp[0], hand[1] - grasp[1]);
    const double dz = hand[2] - grasp[2];
    const bool closed_on_object = gap < t_.k_.object_width + 0.006 && xy < 0.02 && std::abs(dz) < 0.02;
    const bool held = closed_on_object && obj[2] > t_.k_.object_rest_z + 0.005;
    if (!closed_on_object) {
      // Reach: hover above the grasp point, then descend with the fingers open, then close.
      const double hover = t_.kind_ == Kind::kPickPlaceHole ? 0.1 : 0.06;
      if (xy > 0.012) {
        target[0] = grasp[0], target[1] = grasp[1];
        target[2] = std::max(grasp[2] + hover, xy > 0.04 ? grasp[2] + hover : hand[2]);
        grip = -1;
      } else if (dz > 0.008) {
        target[0] = grasp[0], target[1] = grasp[1], target[2] = grasp[2];
        grip = -1;
      } else {
        target[0] = grasp[0], target[1] = grasp[1], target[2] = grasp[2];
        grip = 1;
      }
      return;
    }
    grip = 1;
    if (!held) {  // closed on it, not yet lifted: rise straight up
      target[0] = grasp[0], target[1] = grasp[1], target[2] = grasp[2] + 0.03;
      return;
    }
    // Carry. The hand target is the goal shifted by where the hand holds the object (object - hand offset).
    double off[3];
    for (int i = 0; i < 3; ++i) off[i] = hand[i] - obj[i];
    if (t_.kind_ == Kind::kPegInsertSide) {
      const double* head = d.site_xpos + 3 * t_.peg_head_;
      for (int i = 0; i < 3; ++i) off[i] = hand[i] - head[i];
      // Line up with the hole 3.4 cm in front of its entrance (the target lies 6.6 cm inside), then slide in along
      // -x until the head is 2 cm past the target.
      const bool aligned = std::abs(head[1] - goal[1]) < 0.01 && std::abs(head[2] - goal[2]) < 0.01;
      const double x = aligned ? goal[0] - 0.02 : std::max(goal[0] + kPegLineUp, head[0]);
      target[0] = x + off[0], target[1] = goal[1] + off[1], target[2] = goal[2] + off[2];
      return;
    }
    if (t_.kind_ == Kind::kShelfPlace) {
      // Rise above the board first, then go in over it.
      const double carry_z = goal[2] + 0.015;
      if (obj[2] < carry_z - 0.02) {
        target[0] = goal[0] + off[0], target[1] = std::min(hand[1], goal[1] - 0.12 + off[1]),
        target[2] = carry_z + off[2];
      } else {
        target[0] = goal[0] + off[0], target[1] = goal[1] + off[1], target[2] = carry_z + off[2];
      }
      return;
    }
    if (t_.kind_ == Kind::kSweep) {
      // Carry the cube 2 cm above the table to the goal (Meta-World's script holds it too).
      for (int i = 0; i < 2; ++i) target[i] = goal[i] + off[i];
      target[2] = t_.k_.object_rest_z + 0.02 + off[2];
      return;
    }
    // pick-place-hole: straight up out of the recess, then to the goal.
    if (obj[2] < 0.09 && std::hypot(obj[0] - goal[0], obj[1] - goal[1]) > 0.05) {
      target[0] = hand[0], target[1] = hand[1], target[2] = 0.12 + off[2];
    } else {
      for (int i = 0; i < 3; ++i) target[i] = goal[i] + off[i];
    }
  }

  void sweep(const double* hand, const double* obj, const double* goal, double* target, double& grip) {
    grip = 1;  // closed fingers make a paddle
    double u[2] = {goal[0] - obj[0], goal[1] - obj[1]};
    const double n = std::max(1e-6, std::hypot(u[0], u[1]));
    u[0] /= n, u[1] /= n;
    const double behind = 0.045;  // [m] hand centre behind the puck centre along -u when pushing
    const double bx = obj[0] - behind * u[0], by = obj[1] - behind * u[1];
    const double rx = obj[0] - hand[0], ry = obj[1] - hand[1];
    const double along = rx * u[0] + ry * u[1], lateral = std::abs(rx * u[1] - ry * u[0]);
    const double push_z = t_.k_.object_rest_z + 0.007;  // pads 2 mm above the table, low on the puck's side
    const bool lined_up = along > 0.01 && lateral < 0.02 && hand[2] < push_z + 0.015;
    if (!lined_up) {
      // Get behind the puck: over it when the hand must cross it, otherwise along the table.
      const double far = std::hypot(hand[0] - bx, hand[1] - by);
      target[0] = bx, target[1] = by,
      target[2] = push_z + (far > 0.02 && (along < 0.0 || hand[2] > push_z + 0.03) ? 0.04 : 0.0);
      return;
    }
    // Push, steering the contact point back onto the line to the goal.
    const double lead = std::min(0.05, n);
    target[0] = obj[0] + (lead - behind) * u[0], target[1] = obj[1] + (lead - behind) * u[1], target[2] = push_z;
  }

  const MetaWorldTask& t_;
};

std::unique_ptr<MjTask::Expert> MetaWorldTask::make_expert() const { return std::make_unique<MetaWorldExpert>(*this); }

}  // namespace

std::vector<std::string> metaworld_task_names() {
  return {"shelf-place", "peg-insert-side", "pick-place-hole", "sweep"};
}

std::shared_ptr<const MjTask> make_metaworld_task(const std::string& name, const TaskOptions& o) {
  for (Kind k : {Kind::kShelfPlace, Kind::kPegInsertSide, Kind::kPickPlaceHole, Kind::kSweep})
    if (name == info(k).name) return std::make_shared<MetaWorldTask>(k, o);
  return nullptr;
}

}  // namespace osil::mujoco
