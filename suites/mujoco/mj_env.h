// SPDX-License-Identifier: MIT
// One env class for every MuJoCo task (EnvPool's pattern): MjEnv steps a shared mjModel with its own mjData and
// asks an MjTask for everything task-specific (variant placement, action mapping, observation, success, expert,
// disturbance). Tasks are configuration, not env subclasses.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "suites/core/env.h"
#include "suites/core/rng.h"
#include "suites/mujoco/mj_model.h"

namespace osil::mujoco {

/// Per-episode state that is not in mjData: the env keeps it, tasks read and write it. Saved with the simulator
/// state so a restored episode continues bit for bit.
struct EpisodeState {
  int t = 0;                  ///< Env steps taken.
  int disturbances = 0;       ///< Disturbance events so far (drops forced, random actions applied, pushes).
  bool disturb = false;       ///< Whether this episode's disturbance is active.
  int phase = 0;              ///< Task-defined disturbance phase (e.g. 0 waiting, 1 forcing open, 2 done).
  int phase_since = 0;        ///< Step at which `phase` last changed.
  std::vector<float> memory;  ///< Task-defined (Meta-World-like: the previous frame block).
  Rng rng;                    ///< The disturbance's random stream, drawn from the episode seed.
};

/// The points a picture of an episode follows [m, world frame].
struct TrackedPoints {
  double effector[3];  ///< Fingertip, scoop tips or tool centre point.
  double object[3];    ///< The manipulated object (Reacher: the target).
  double goal[3];
};

/// What a task is: sizes, model, timing, names. Filled by each task's constructor.
struct MjTaskDef {
  std::string name;    ///< e.g. "reacher", "shelf-place".
  std::string model;   ///< Bundled model name (assets/<model>.xml).
  int frame_skip = 1;  ///< mj_step calls per env step.
  int horizon = 50;    ///< Env steps before truncation.
  size_t sim_dim = 0;  ///< Size of the OSIL reward's matching space (sim_state).
  Box obs_space, act_space;
  double start_noise = 0;  ///< Default half-width of the start perturbation (task-defined unit, see start_noise_unit).
  std::string start_noise_unit;
  bool terminate_on_success = false;  ///< Gymnasium Reacher/Pusher never terminate; Meta-World-like tasks do.
};

class MjTask {
 public:
  explicit MjTask(MjTaskDef def) : def_(std::move(def)) {}
  virtual ~MjTask() = default;
  const MjTaskDef& def() const { return def_; }

  /// Draws a task variant (goal / object placements) for the dataset generator.
  virtual std::vector<double> sample_variant(Rng& rng) const = 0;
  /// Puts the model in its variant at the start of an episode (after mj_resetData): object and goal placements,
  /// plus the start perturbation of the robot drawn from `rng` (what Gymnasium's reset randomises).
  virtual void reset_to_variant(const std::vector<double>& params, Rng& rng, const mjModel& m, mjData& d) const = 0;
  /// Perturbs a restored demo state by up to `noise` (the task's start_noise unit); noise 0 leaves it exact.
  virtual void perturb_start(double noise, Rng& rng, const mjModel& m, mjData& d) const = 0;
  /// Writes the action (clipped to the action space by the env, then possibly rewritten by disturb) into ctrl or
  /// the mocap target.
  virtual void apply_action(const float* action, const mjModel& m, mjData& d) const = 0;
  /// The disturbance hook, called before apply_action on disturbed episodes; may edit the action in place or
  /// change the simulator (a push on the arm).
  virtual void disturb(float* action, const mjModel& m, mjData& d, EpisodeState& ep) const = 0;
  /// The disturbance at reset, on disturbed episodes, before the first observation (the manipulation suite's shifted
  /// objects); may draw from ep.rng and count in ep.disturbances.
  virtual void disturb_at_reset(const mjModel& m, mjData& d, EpisodeState& ep) const {}
  /// Called once after the episode's first observation state is set (reset) to initialise ep.memory.
  virtual void begin_episode(const mjModel& m, const mjData& d, EpisodeState& ep) const {}
  virtual void observe(const mjModel& m, const mjData& d, const EpisodeState& ep, float* obs) const = 0;
  /// Called after each env step, after observe: lets a task roll its memory forward.
  virtual void end_step(const mjModel& m, const mjData& d, EpisodeState& ep) const {}
  /// The OSIL reward's matching space (sim_dim values) computed from the observation.
  virtual void sim_state(const float* obs, double* out) const = 0;
  virtual bool success(const mjModel& m, const mjData& d) const = 0;
  /// Whether the episode has failed (an object fell off the desk, a forbidden contact), checked after every
  /// simulator step so a brief contact is not missed; a failure ends the episode with task reward -1.
  virtual bool failure(const mjModel& m, const mjData& d) const { return false; }
  /// Success definition for run files.
  virtual json success_definition() const = 0;
  virtual TrackedPoints tracked(const mjModel& m, const mjData& d) const = 0;
  /// What the disturbance does, for run files and docs.
  virtual json disturbance_definition() const = 0;

  /// A scripted expert: maps the full simulator (it may read anything, it is privileged) to an action.
  class Expert {
   public:
    virtual ~Expert() = default;
    virtual void reset(const std::vector<double>& params) {}
    /// May compute derived quantities in d (mj_comPos for Jacobians); never changes the simulator state.
    virtual void act(const mjModel& m, mjData& d, float* action) = 0;
  };
  virtual std::unique_ptr<Expert> make_expert() const = 0;
  virtual std::string expert_name() const = 0;
  virtual int expert_version() const { return 1; }
  /// The region of the variant space a variant lies in, for per-region expert success (e.g. where Pusher's object
  /// starts); one region by default.
  virtual std::string variant_region(const std::vector<double>& params) const { return "all"; }

 private:
  MjTaskDef def_;
};

/// The full simulator state of an mjData: time, qpos, qvel, act, mocap_pos, mocap_quat, qacc_warmstart (the
/// warm start makes a restored trajectory bit-identical; MuJoCo 2.2 has no mj_getState).
size_t full_state_size(const mjModel& m);
void get_full_state(const mjModel& m, const mjData& d, double* out);
void set_full_state(const mjModel& m, const double* in, mjData& d);

class MjEnv : public Env {
 public:
  /// `disturb`: the setting's disturbance is on (EpisodeSpec::disturb can still switch it off per episode).
  MjEnv(std::shared_ptr<const MjTask> task, bool disturb);
  const Box& observation_space() const override { return task_->def().obs_space; }
  const Box& action_space() const override { return task_->def().act_space; }
  int horizon() const override { return task_->def().horizon; }
  /// Restores the demo's full state at spec.start_step when the demo has one; otherwise draws a fresh start of
  /// the demo's variant from the seed. Then perturbs it by start_noise.
  const float* reset(const EpisodeSpec& spec) override;
  const StepResult& step(const float* action) override;
  int disturbances() const override { return ep_.disturbances; }
  size_t sim_dim() const override { return task_->def().sim_dim; }
  void sim_state(double* out) const override { task_->sim_state(obs_.data(), out); }

  /// Starts an episode of a variant from a fresh random start (the dataset generator's entry point); `disturb`
  /// applies only when the setting has a disturbance.
  const float* reset_variant(const std::vector<double>& params, uint64_t seed, bool disturb);

  /// Env-level save/restore: the simulator's full state plus the episode state.
  struct Snapshot {
    std::vector<double> sim;
    EpisodeState episode;
    std::vector<float> obs;
  };
  Snapshot save() const;
  void restore(const Snapshot& s);

  const mjModel& model() const { return *model_; }
  const mjData& data() const { return *data_; }
  mjData& mutable_data() { return *data_; }                             /// For experts (derived quantities only).
  const std::vector<float>& applied_action() const { return action_; }  /// After clipping and disturbance.
  const MjTask& task() const { return *task_; }
  size_t full_state_dim() const { return full_dim_; }
  /// The per-step stride of Demo::full_states this env reads: full_state_dim() unless a multi-task dataset pads
  /// every task's state to its largest (the values past full_state_dim() are zeros).
  void set_full_state_stride(size_t stride);
  void full_state(double* out) const { get_full_state(*model_, *data_, out); }
  TrackedPoints tracked() const { return task_->tracked(*model_, *data_); }

 private:
  void begin(uint64_t seed, bool disturb);

  std::shared_ptr<const MjTask> task_;
  ModelPtr model_;
  std::unique_ptr<mjData, void (*)(mjData*)> data_;
  bool setting_disturb_;
  size_t full_dim_;
  size_t full_stride_;
  EpisodeState ep_;
  std::vector<float> obs_, action_;
  std::vector<double> scratch_;
  StepResult result_;
};

}  // namespace osil::mujoco
