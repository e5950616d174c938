// SPDX-License-Identifier: MIT
// Gymnasium's Reacher-v5 and Pusher-v5, with scripted experts. Frames: world, metres, radians, seconds.
#include <algorithm>
#include <cmath>

#include "suites/core/error.h"
#include "suites/mujoco/mj_tasks.h"

namespace osil::mujoco {
namespace {

Box box(size_t n, float lo, float hi, const std::vector<std::string>& names) {
  Box b;
  b.low.assign(n, lo);
  b.high.assign(n, hi);
  b.names = names;
  return b;
}

double wrap_angle(double a) { return std::remainder(a, 2 * M_PI); }

// The arm-push disturbance of the Gymnasium tasks: once per episode, at a step drawn from [first, last], every arm
// joint's velocity gets a kick of +-(speed / 2 .. speed) [rad/s] with a random sign, as if the arm were bumped.
struct ArmPush {
  int first, last, dofs;
  double speed;  // [rad/s]
  void apply(mjData& d, EpisodeState& ep) const {
    if (ep.phase == 0) {  // draw the step once, at the first step of the episode
      ep.phase = 1;
      ep.phase_since = first + static_cast<int>(ep.rng.index(static_cast<uint64_t>(last - first + 1)));
    }
    if (ep.phase == 1 && ep.t == ep.phase_since) {
      for (int j = 0; j < dofs; ++j) {
        const double kick = ep.rng.uniform(0.5 * speed, speed);
        d.qvel[j] += ep.rng.bernoulli(0.5) ? kick : -kick;
      }
      ep.phase = 2;
      ++ep.disturbances;
    }
  }
  json to_json() const {
    return {{"name", "arm_push"},
            {"description",
             "once, at a uniformly drawn step, each arm joint's velocity is kicked by a random sign "
             "times U(speed/2, speed)"},
            {"first_step", first},
            {"last_step", last},
            {"speed", speed},
            {"unit", "rad/s"}};
  }
};

// ------------------------------------------------------------------------------------------------------------------
// Reacher: a 2-link planar arm; the target's two slides hold its world x, y.

constexpr double kReacherLink0 = 0.1;           // [m] joint0 to joint1
constexpr double kReacherLink1 = 0.11;          // [m] joint1 to the fingertip centre
constexpr double kReacherSuccessRadius = 0.02;  // [m] fingertip-target distance at the final step

class Reacher : public MjTask {
 public:
  explicit Reacher(const TaskOptions& o) : MjTask(def(o)) {
    const mjModel& m = *bundled_model("reacher");
    tip_ = object_id(m, mjOBJ_BODY, "fingertip");
    target_ = object_id(m, mjOBJ_BODY, "target");
  }

  static MjTaskDef def(const TaskOptions& o) {
    MjTaskDef d;
    d.name = "reacher";
    d.model = "reacher";
    d.frame_skip = 2;  // 2 x 0.01 s
    d.horizon = o.horizon > 0 ? o.horizon : 50;
    d.obs_space = box(
        10, -INFINITY, INFINITY,
        {"cos joint0", "cos joint1", "sin joint0", "sin joint1", "target x [m]", "target y [m]",
         "joint0 velocity [rad/s]", "joint1 velocity [rad/s]", "fingertip - target x [m]", "fingertip - target y [m]"});
    d.act_space = box(2, -1, 1, {"joint0 torque [x200 N m]", "joint1 torque [x200 N m]"});
    d.sim_dim = 10;
    d.start_noise = o.start_noise >= 0 ? o.start_noise : 0.1;
    d.start_noise_unit = "rad, uniform per arm joint";
    return d;
  }

  std::vector<double> sample_variant(Rng& rng) const override {
    // Gymnasium: U(-0.2, 0.2)^2 redrawn until inside the disc of radius 0.2.
    while (true) {
      const double x = rng.uniform(-0.2, 0.2), y = rng.uniform(-0.2, 0.2);
      if (std::hypot(x, y) < 0.2) return {x, y};
    }
  }

  void reset_to_variant(const std::vector<double>& p, Rng& rng, const mjModel& m, mjData& d) const override {
    for (int i = 0; i < 2; ++i) d.qpos[i] = m.qpos0[i] + rng.uniform(-0.1, 0.1);
    d.qpos[2] = p[0];
    d.qpos[3] = p[1];
    for (int i = 0; i < 2; ++i) d.qvel[i] = rng.uniform(-0.005, 0.005);
    d.qvel[2] = d.qvel[3] = 0;
  }

  void perturb_start(double noise, Rng& rng, const mjModel& m, mjData& d) const override {
    for (int i = 0; i < 2; ++i) d.qpos[i] += rng.uniform(-noise, noise);
    d.qpos[1] = std::clamp(d.qpos[1], -3.0, 3.0);
  }

  void apply_action(const float* a, const mjModel& m, mjData& d) const override {
    d.ctrl[0] = a[0];
    d.ctrl[1] = a[1];
  }

  void observe(const mjModel& m, const mjData& d, const EpisodeState&, float* o) const override {
    o[0] = static_cast<float>(std::cos(d.qpos[0]));
    o[1] = static_cast<float>(std::cos(d.qpos[1]));
    o[2] = static_cast<float>(std::sin(d.qpos[0]));
    o[3] = static_cast<float>(std::sin(d.qpos[1]));
    o[4] = static_cast<float>(d.qpos[2]);
    o[5] = static_cast<float>(d.qpos[3]);
    o[6] = static_cast<float>(d.qvel[0]);
    o[7] = static_cast<float>(d.qvel[1]);
    o[8] = static_cast<float>(d.xpos[3 * tip_] - d.xpos[3 * target_]);
    o[9] = static_cast<float>(d.xpos[3 * tip_ + 1] - d.xpos[3 * target_ + 1]);
  }

  void sim_state(const float* obs, double* out) const override {
    for (int i = 0; i < 10; ++i) out[i] = obs[i];
  }

  double distance(const mjData& d) const {
    return std::hypot(d.xpos[3 * tip_] - d.xpos[3 * target_], d.xpos[3 * tip_ + 1] - d.xpos[3 * target_ + 1]);
  }
  bool success(const mjModel&, const mjData& d) const override { return distance(d) < kReacherSuccessRadius; }
  void disturb(float*, const mjModel&, mjData& d, EpisodeState& ep) const override { kPush.apply(d, ep); }
  json disturbance_definition() const override { return kPush.to_json(); }
  TrackedPoints tracked(const mjModel&, const mjData& d) const override {
    TrackedPoints p;
    for (int i = 0; i < 3; ++i) p.effector[i] = d.xpos[3 * tip_ + i], p.object[i] = p.goal[i] = d.xpos[3 * target_ + i];
    return p;
  }
  json success_definition() const override {
    return {{"name", "fingertip_near_target"},
            {"threshold", kReacherSuccessRadius},
            {"unit", "m (fingertip centre to target centre, xy)"},
            {"when", "final step (the episode never terminates early)"}};
  }

  // Inverse kinematics to the target, then a joint PD law. With armature 1 kg m^2 dominating the inertia and gear
  // 200, q'' ~= 200 u - q': Kp = 4.5, Kd = 0.295 give a critically damped ~30 rad/s loop.
  class Expert : public MjTask::Expert {
   public:
    void act(const mjModel&, mjData& d, float* a) override {
      const double x = d.qpos[2], y = d.qpos[3];
      const double r2 = x * x + y * y;
      double c1 =
          (r2 - kReacherLink0 * kReacherLink0 - kReacherLink1 * kReacherLink1) / (2 * kReacherLink0 * kReacherLink1);
      c1 = std::clamp(c1, -1.0, 1.0);
      double q1 = std::min(std::acos(c1), 3.0);
      if (d.qpos[1] < 0) q1 = -q1;  // keep the elbow on the side it starts on
      const double q0 =
          std::atan2(y, x) - std::atan2(kReacherLink1 * std::sin(q1), kReacherLink0 + kReacherLink1 * std::cos(q1));
      const double e0 = wrap_angle(q0 - d.qpos[0]);
      const double e1 = q1 - d.qpos[1];
      a[0] = static_cast<float>(std::clamp(kKp * e0 - kKd * d.qvel[0], -1.0, 1.0));
      a[1] = static_cast<float>(std::clamp(kKp * e1 - kKd * d.qvel[1], -1.0, 1.0));
    }

   private:
    static constexpr double kKp = 4.5, kKd = 0.295;
  };
  std::unique_ptr<MjTask::Expert> make_expert() const override { return std::make_unique<Expert>(); }
  std::string expert_name() const override { return "reacher-ik-pd"; }

 private:
  int tip_ = -1, target_ = -1;
  static constexpr ArmPush kPush{10, 30, 2, 10.0};  // a bump the 50-step episode can still recover from
};

// ------------------------------------------------------------------------------------------------------------------
// Pusher: a 7-joint arm pushes a cylinder over the table to a fixed goal.

constexpr double kPusherSuccessRadius = 0.08;  // [m] object-goal distance in xy at the final step
constexpr int kPusherArmDofs = 7;

class Pusher : public MjTask {
 public:
  explicit Pusher(const TaskOptions& o) : MjTask(def(o)) {
    const mjModel& m = *bundled_model("pusher");
    tips_ = object_id(m, mjOBJ_BODY, "tips_arm");
    object_ = object_id(m, mjOBJ_BODY, "object");
    goal_ = object_id(m, mjOBJ_BODY, "goal");
    wrist_ = object_id(m, mjOBJ_BODY, "r_wrist_roll_link");
    shoulder_ = object_id(m, mjOBJ_BODY, "r_shoulder_lift_link");
  }

  static MjTaskDef def(const TaskOptions& o) {
    MjTaskDef d;
    d.name = "pusher";
    d.model = "pusher";
    d.frame_skip = 5;  // 5 x 0.01 s
    d.horizon = o.horizon > 0 ? o.horizon : 100;
    std::vector<std::string> names;
    static const char* joints[] = {"shoulder_pan", "shoulder_lift", "upper_arm_roll", "elbow_flex",
                                   "forearm_roll", "wrist_flex",    "wrist_roll"};
    for (const char* j : joints) names.push_back(std::string(j) + " [rad]");
    for (const char* j : joints) names.push_back(std::string(j) + " velocity [rad/s]");
    for (const char* b : {"tips_arm", "object", "goal"})
      for (const char* c : {"x", "y", "z"}) names.push_back(std::string(b) + " " + c + " [m]");
    d.obs_space = box(23, -INFINITY, INFINITY, names);
    std::vector<std::string> act;
    for (const char* j : joints) act.push_back(std::string(j) + " torque [N m]");
    d.act_space = box(7, -2, 2, act);
    d.sim_dim = 23;
    // Gymnasium's Pusher reset draws no joint angles, only the arm's joint velocities, U(+-0.005) rad/s: an
    // evaluation episode starts at its demo's state with those velocities drawn again.
    d.start_noise = o.start_noise >= 0 ? o.start_noise : 0.005;
    d.start_noise_unit = "rad/s, arm joint velocities redrawn uniform in +-noise (Gymnasium's reset)";
    return d;
  }

  std::vector<double> sample_variant(Rng& rng) const override {
    // Gymnasium: (U(-0.3, 0), U(-0.2, 0.2)) redrawn until its norm exceeds 0.17, written to qpos[7] (the y slide)
    // and qpos[8] (the x slide). The goal stays at its slides' zero.
    while (true) {
      const double first = rng.uniform(-0.3, 0.0), second = rng.uniform(-0.2, 0.2);
      if (std::hypot(first, second) > 0.17) return {first, second};
    }
  }

  void reset_to_variant(const std::vector<double>& p, Rng& rng, const mjModel& m, mjData& d) const override {
    for (int i = 0; i < m.nq; ++i) d.qpos[i] = m.qpos0[i];
    d.qpos[7] = p[0];
    d.qpos[8] = p[1];
    d.qpos[9] = d.qpos[10] = 0;
    for (int i = 0; i < m.nv; ++i) d.qvel[i] = i < kPusherArmDofs ? rng.uniform(-0.005, 0.005) : 0.0;
  }

  void perturb_start(double noise, Rng& rng, const mjModel&, mjData& d) const override {
    for (int i = 0; i < kPusherArmDofs; ++i) d.qvel[i] = rng.uniform(-noise, noise);
  }

  void apply_action(const float* a, const mjModel&, mjData& d) const override {
    for (int i = 0; i < kPusherArmDofs; ++i) d.ctrl[i] = a[i];
  }

  void observe(const mjModel&, const mjData& d, const EpisodeState&, float* o) const override {
    for (int i = 0; i < 7; ++i) o[i] = static_cast<float>(d.qpos[i]);
    for (int i = 0; i < 7; ++i) o[7 + i] = static_cast<float>(d.qvel[i]);
    // Gymnasium's get_body_com returns the body's origin (xpos), not its centre of mass: for tips_arm they are
    // 0.1 m apart along the wrist's x axis.
    int k = 14;
    for (int b : {tips_, object_, goal_})
      for (int c = 0; c < 3; ++c) o[k++] = static_cast<float>(d.xpos[3 * b + c]);
  }

  void sim_state(const float* obs, double* out) const override {
    for (int i = 0; i < 23; ++i) out[i] = obs[i];
  }

  double object_goal(const mjData& d) const {
    return std::hypot(d.xpos[3 * object_] - d.xpos[3 * goal_], d.xpos[3 * object_ + 1] - d.xpos[3 * goal_ + 1]);
  }
  bool success(const mjModel&, const mjData& d) const override { return object_goal(d) < kPusherSuccessRadius; }
  void disturb(float*, const mjModel&, mjData& d, EpisodeState& ep) const override { kPush.apply(d, ep); }
  json disturbance_definition() const override { return kPush.to_json(); }
  TrackedPoints tracked(const mjModel&, const mjData& d) const override {
    TrackedPoints p;
    for (int i = 0; i < 3; ++i)  // the effector: the scoop tips' centre (tips_arm's centre of mass)
      p.effector[i] = d.xipos[3 * tips_ + i], p.object[i] = d.xpos[3 * object_ + i], p.goal[i] = d.xpos[3 * goal_ + i];
    return p;
  }
  // Where the object starts, on a 3 x 3 grid over the start box (world x 0.25-0.65 m, y -0.35 to -0.05 m; the arm's
  // base is at (0, -0.6)): "x<i>y<j>", i and j from 0 (nearest the base) to 2.
  std::string variant_region(const std::vector<double>& p) const override {
    const int i = std::clamp(static_cast<int>((p[1] + 0.2) / (0.4 / 3)), 0, 2);  // x slide in [-0.2, 0.2]
    const int j = std::clamp(static_cast<int>((p[0] + 0.3) / 0.1), 0, 2);        // y slide in [-0.3, 0]
    return "x" + std::to_string(i) + "y" + std::to_string(j);
  }
  json success_definition() const override {
    return {{"name", "object_near_goal"},
            {"threshold", kPusherSuccessRadius},
            {"unit", "m (object centre to goal centre, xy)"},
            {"when", "final step (the episode never terminates early)"}};
  }

  // How the expert pushes: which side of the scoop meets the object (the scoop's yaw about the push direction: 0
  // pushes with the inside of the U, pi with the back of its bar, +-pi/2 with a prong's outer side), how far behind
  // the object it comes down, how hard it holds the scoop level, and an optional first leg to a via point.
  struct PushPlan {
    double yaw = 0;        // [rad]
    double behind = 0.12;  // [m] approach point behind the object's centre, along the push
    double level = 1;      // weight of the "scoop level" (wrist z up) term
    double hover = 0.2;    // [m] above the object's centre while moving to the approach point
    bool via = false;
    double via_xy[2] = {0, 0};  // [m, world] first push the object here, then to the goal
  };

  // Operational-space pushing with MuJoCo's Jacobians: the contact point of the scoop follows phase targets (above
  // the approach point, down behind the object, then through the object towards its leg's end) by
  // tau = Jp^T (Kp e - Kd v) + Jr^T (orientation), clipped to +-2 N m.
  class PushController {
   public:
    PushController(const Pusher& task, const PushPlan& plan) : t_(task), plan_(plan) {}
    void act(const mjModel& m, mjData& d, float* a);

   private:
    const Pusher& t_;
    PushPlan plan_;
    int phase_ = 0;
    bool leg2_ = false;  // on the via plan's second leg
    bool ref_init_ = false;
    double ref_[3] = {0, 0, 0}, hold_[2] = {0, 0};
  };

  // The expert is privileged and the simulator deterministic: before its first step it simulates the episode under
  // each push plan in a fixed order on a copy of the simulator (the env's own step: clipped torques, frame_skip
  // mj_steps, kinematics) and executes the first plan that succeeds (the closest one if none does), so the demo it
  // records is that simulation step for step.
  class Expert : public MjTask::Expert {
   public:
    explicit Expert(const Pusher& task) : t_(task) {}
    void reset(const std::vector<double>&) override { chosen_.reset(); }
    void act(const mjModel& m, mjData& d, float* a) override;

   private:
    const Pusher& t_;
    std::unique_ptr<PushController> chosen_;
  };
  std::unique_ptr<MjTask::Expert> make_expert() const override { return std::make_unique<Expert>(*this); }
  std::string expert_name() const override { return "pusher-jacobian-push"; }
  int expert_version() const override { return 2; }  // 2: simulate-and-select over push plans

  /// The push plans the expert tries, in order, for the scene in `d` (where the object, the goal and the shoulder are).
  std::vector<PushPlan> push_plans(const mjData& d) const;

  int tips_ = -1, object_ = -1, goal_ = -1, wrist_ = -1, shoulder_ = -1;
  static constexpr ArmPush kPush{20, 60, kPusherArmDofs, 2.0};
};

std::vector<Pusher::PushPlan> Pusher::push_plans(const mjData& d) const {
  std::vector<PushPlan> plans;
  const double yaws[] = {0, 0.5, -0.5, 1.0, -1.0, M_PI / 2, -M_PI / 2, M_PI};
  for (double hover : {0.2, 0.35})
    for (double level : {1.0, 0.2, 0.0})
      for (double behind : {0.12, 0.18})
        for (double yaw : yaws) {
          PushPlan p;
          p.yaw = yaw, p.behind = behind, p.level = level, p.hover = hover;
          plans.push_back(p);
        }
  // Two legs: first move the object away from the arm's base (along x, along y, or radially from the shoulder),
  // then to the goal.
  const double *obj = d.xpos + 3 * object_, *goal_xy = d.xpos + 3 * goal_, *shoulder_xy = d.xpos + 3 * shoulder_;
  const double rl = std::hypot(obj[0] - shoulder_xy[0], obj[1] - shoulder_xy[1]);
  const double away[3][2] = {{1, 0}, {0, 1}, {(obj[0] - shoulder_xy[0]) / rl, (obj[1] - shoulder_xy[1]) / rl}};
  for (double leg : {0.1, 0.16})
    for (const auto& dir : away)
      for (double yaw : {0.0, 0.5, -0.5, M_PI}) {
        PushPlan p;
        p.yaw = yaw, p.via = true;
        p.via_xy[0] = obj[0] + leg * dir[0], p.via_xy[1] = obj[1] + leg * dir[1];
        if (std::hypot(p.via_xy[0] - goal_xy[0], p.via_xy[1] - goal_xy[1]) > 0.05) plans.push_back(p);
      }
  return plans;
}

void Pusher::Expert::act(const mjModel& m, mjData& d, float* a) {
  if (!chosen_) {
    const std::vector<PushPlan> plans = t_.push_plans(d);
    std::unique_ptr<mjData, void (*)(mjData*)> sim(mj_makeData(&m), mj_deleteData);
    std::vector<float> action(kPusherArmDofs);
    double best = INFINITY;
    size_t best_plan = 0;
    for (size_t i = 0; i < plans.size() && best >= kPusherSuccessRadius; ++i) {
      mj_copyData(sim.get(), &m, &d);
      PushController c(t_, plans[i]);
      for (int step = 0; step < t_.MjTask::def().horizon; ++step) {
        c.act(m, *sim, action.data());
        t_.apply_action(action.data(), m, *sim);
        for (int k = 0; k < t_.MjTask::def().frame_skip; ++k) mj_step(&m, sim.get());
        mj_kinematics(&m, sim.get());
      }
      const double miss = t_.object_goal(*sim);
      if (miss < best) best = miss, best_plan = i;
    }
    chosen_ = std::make_unique<PushController>(t_, plans[best_plan]);
  }
  chosen_->act(m, d, a);
}

void Pusher::PushController::act(const mjModel& m, mjData& d, float* a) {
  mj_comPos(&m, &d);  // Jacobians need cdof

  const double* R = d.xmat + 9 * t_.wrist_;  // wrist frame, row-major: column j is the frame's axis j in world
  const double* obj = d.xpos + 3 * t_.object_;
  const double* goal = d.xpos + 3 * t_.goal_;
  const bool to_via = plan_.via && !leg2_;
  const double end[2] = {to_via ? plan_.via_xy[0] : goal[0], to_via ? plan_.via_xy[1] : goal[1]};
  double u[2] = {end[0] - obj[0], end[1] - obj[1]};
  const double ul = std::max(1e-6, std::hypot(u[0], u[1]));
  u[0] /= ul, u[1] /= ul;
  // The wrist's x axis is the push direction turned by yaw; in the wrist frame the push direction is then
  // (cos yaw, -sin yaw). The object sits 0.07 m (its radius and the capsule's) beyond the scoop face that meets it,
  // and the tracked point 0.02 m behind the object's centre.
  const double cy = std::cos(plan_.yaw), sy = std::sin(plan_.yaw);
  const double uw[2] = {cy, -sy};
  // The scoop point that meets the object [m, wrist frame]: the bar's middle (its inside, or its back at a yaw
  // near pi), or a prong's outer side at a yaw near +-pi/2.
  const bool prong = std::abs(plan_.yaw) >= 1.2 && std::abs(plan_.yaw) <= 2.5;
  const double face[2] = {prong ? 0.05 : 0.0, prong ? (plan_.yaw > 0 ? -0.1 : 0.1) : 0.0};
  const double local[3] = {face[0] + 0.05 * uw[0], face[1] + 0.05 * uw[1], 0.0};
  double p[3];
  for (int r = 0; r < 3; ++r)
    p[r] = d.xpos[3 * t_.wrist_ + r] + R[3 * r] * local[0] + R[3 * r + 1] * local[1] + R[3 * r + 2] * local[2];
  const double z_push = obj[2];
  const double behind = plan_.behind;
  const double ax = obj[0] - behind * u[0], ay = obj[1] - behind * u[1];
  double target[3];
  if (phase_ == 0) {
    target[0] = ax, target[1] = ay, target[2] = z_push + plan_.hover;  // well above the object's top
    if (std::hypot(p[0] - target[0], p[1] - target[1]) < 0.04 && std::abs(p[2] - target[2]) < 0.05) phase_ = 1;
  }
  if (phase_ == 1) {
    target[0] = ax, target[1] = ay, target[2] = z_push;
    if (std::abs(p[2] - z_push) < 0.03 && std::hypot(p[0] - ax, p[1] - ay) < 0.05) phase_ = 2;
  }
  if (phase_ == 2) {
    // Lost the object (it slid along the scoop or got past it): approach again from behind.
    const double rx = obj[0] - p[0], ry = obj[1] - p[1];
    const double along = rx * u[0] + ry * u[1], lateral = std::abs(rx * u[1] - ry * u[0]);
    if (along < -0.03 || lateral > 0.07) phase_ = 0;
  }
  if (phase_ == 2) {
    // Push the contact point to just past the object centre, re-aimed at the leg's end every step.
    const double to_end = std::hypot(end[0] - obj[0], end[1] - obj[1]);
    const double lead = std::min(0.08, to_end) - 0.02;
    target[0] = obj[0] + lead * u[0], target[1] = obj[1] + lead * u[1], target[2] = z_push;
    if (to_end < 0.02) {
      if (to_via) {
        leg2_ = true;  // the second leg starts with a new approach from behind
        phase_ = 0;
      } else {
        phase_ = 3;
        for (int r = 0; r < 2; ++r) hold_[r] = p[r] - 0.04 * u[r];
      }
    }
  }
  if (phase_ == 3) {
    // Done: back off a little along the push line and stay, so the object is left at the goal.
    target[0] = hold_[0], target[1] = hold_[1], target[2] = z_push;
  }
  // Track a reference that moves to the phase target in straight lines at a bounded speed: Jacobian-transpose
  // control of a far target swings the folded arm along curves that sweep the object away.
  if (!ref_init_) {
    for (int r = 0; r < 3; ++r) ref_[r] = p[r];
    ref_init_ = true;
  }
  {
    double step[3], n = 0;
    for (int r = 0; r < 3; ++r) step[r] = target[r] - ref_[r], n += step[r] * step[r];
    n = std::sqrt(n);
    const double vmax = 0.03;  // [m per env step]
    const double k = n > vmax ? vmax / n : 1.0;
    for (int r = 0; r < 3; ++r) ref_[r] += k * step[r], target[r] = ref_[r];
  }
  std::vector<mjtNum> jacp(3 * m.nv), jacr(3 * m.nv);
  mj_jac(&m, &d, jacp.data(), jacr.data(), p, t_.wrist_);
  double f[3], vel[3] = {0, 0, 0}, w[3] = {0, 0, 0};
  for (int r = 0; r < 3; ++r)
    for (int j = 0; j < kPusherArmDofs; ++j) {
      vel[r] += jacp[r * m.nv + j] * d.qvel[j];
      w[r] += jacr[r * m.nv + j] * d.qvel[j];
    }
  const double kp = 60, kd = 6;
  for (int r = 0; r < 3; ++r) f[r] = kp * (target[r] - p[r]) - kd * vel[r];
  // Orientation: the wrist's x axis along the push direction turned by yaw, its z axis up (weighted by level).
  const double xw[3] = {R[0], R[3], R[6]}, zw[3] = {R[2], R[5], R[8]};
  const double xd[3] = {u[0] * cy - u[1] * sy, u[0] * sy + u[1] * cy, 0}, zd[3] = {0, 0, plan_.level};
  double e[3];
  e[0] = xw[1] * xd[2] - xw[2] * xd[1] + zw[1] * zd[2] - zw[2] * zd[1];
  e[1] = xw[2] * xd[0] - xw[0] * xd[2] + zw[2] * zd[0] - zw[0] * zd[2];
  e[2] = xw[0] * xd[1] - xw[1] * xd[0] + zw[0] * zd[1] - zw[1] * zd[0];
  const double kr = 1, kdr = 0.1;
  for (int j = 0; j < kPusherArmDofs; ++j) {
    double tau = 0;
    for (int r = 0; r < 3; ++r) tau += jacp[r * m.nv + j] * f[r] + jacr[r * m.nv + j] * (kr * e[r] - kdr * w[r]);
    a[j] = static_cast<float>(std::clamp(tau, -2.0, 2.0));
  }
}

}  // namespace

std::vector<std::string> gym_task_names() { return {"reacher", "pusher"}; }

std::shared_ptr<const MjTask> make_gym_task(const std::string& name, const TaskOptions& o) {
  if (name == "reacher") return std::make_shared<Reacher>(o);
  if (name == "pusher") return std::make_shared<Pusher>(o);
  return nullptr;
}

}  // namespace osil::mujoco
