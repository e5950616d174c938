// SPDX-License-Identifier: MIT
// DDT: the demonstration transformer trained by SAC with the OSIL reward (paper Alg. 1-2, App. D).
// Read top to bottom in ddt_learner.cc: config and presets, buffers, the SAC update, the training loop,
// checkpoints, the imitator.
#pragma once

#include <limits>
#include <memory>

#include "benchmark/learner.h"
#include "ddt/networks.h"
#include "ddt/options.h"
#include "ddt/osil_reward.h"

namespace osil::ddt {

class FlatParameters;

/// Version of the saved network layout (2: ensemble layers, weights [E, out, in]; the critics are one two-member
/// module). Models and checkpoints of another format are refused with a message.
constexpr int kNetworkFormat = 2;

struct DdtConfig {
  std::string preset = "quick";
  /// Which kit learner this configures (recorded when not ddt): its method preset set the trunks and the reward.
  Method method = kDdt;
  NetDef actor, critic;
  int64_t batch = 256;      ///< Transitions per update, over all demos of the batch.
  int demos_per_batch = 6;  ///< Demo buffers per batch (paper: 5 plus the current one).
  double demo_share = 0.2;  ///< Share of each demo's rows taken from its demonstration (paper: 20%).
  double gamma = 0.99, tau = 0.005;
  std::string optimizer = "rmsprop";  ///< rmsprop (paper) or adam.
  double lr = 5e-5;
  double weight_decay = 0;  ///< trans4osil: the optimiser's weight decay (the authors' BC_optim: 1e-4 at paper).
  double init_alpha = 0.2;  ///< Initial entropy temperature (the authors' log 0.2).
  /// SAC's target entropy [nats]; NaN means the paper's -|A|. Higher keeps the policy wider (more exploration).
  double target_entropy = std::numeric_limits<double>::quiet_NaN();
  int64_t buffer_per_demo = 100000;
  int64_t total_buffer = 2000000;  ///< Per-demo capacity is min(buffer_per_demo, total_buffer / demos).
  int64_t env_steps = 20000000;
  double updates_per_step = 1.0;
  int64_t warmup_steps = 1000;  ///< Env steps before the first update.
  int num_envs = 8;             ///< Episodes stepped together with one batched actor forward.
  double start_noise = -1;      ///< Start noise at training, in the setting's units; < 0: the setting's own (VPAM 0.1).
  /// The share of training episodes with the setting's disturbance on (option disturbed_episodes; default 1, every
  /// episode; the authors disturb 10% of their Meta-World training episodes).
  double disturbed_episodes = 1;
  OsilRewardDef reward;
  bool curriculum = false;  ///< The authors' failure-rate curriculum over demos.
  /// Time-outs in the TD target: false bootstraps them (the rule, a time-out is not a failure); true treats
  /// them as terminal, as the authors' code does (option timeouts=terminal). With the bootstrap, a critic that
  /// cannot tell a blocked place from the same place without obstacle keeps the blocked place's value high, since
  /// nothing ever ends there (docs/ddt-experiments.md).
  bool timeouts_terminal = false;
  /// Stalls end as failures in training rollouts (a deviation, default 0 = off): an episode whose furthest nearest
  /// demo step has not advanced for this many steps ends there, its last transition stored as a death (task reward
  /// -1, terminal, no bootstrap). The evaluated policy loses most new-demo obstacle episodes by waiting or cycling
  /// in front of the obstacle until the time limit (docs/ddt-experiments.md); with the wait bootstrapped,
  /// nothing in a time-out's rows says it failed. Tallied as time-outs, with `stall_ends` beside them.
  int stall_end = 0;
  /// n-step returns in the replay rows (a deviation, default 1 = SAC's one-step target): y = sum_{i<n} gamma^i
  /// r_{t+i} + gamma^n (min Q'(s_{t+n}, a') - alpha log pi), shorter at an episode's end (NStepQueue). Off-policy
  /// without correction, as in Rainbow/R2D2-style agents; it carries a detour's value n steps back per backup
  /// where one-step targets through slow target critics take ~n times longer (docs/ddt-experiments.md).
  int n_step = 1;
  /// Mean-action rollouts (a deviation, default 0 = off): this share of training episodes acts with the
  /// deterministic action scale * tanh(mu) -- the evaluation policy -- instead of policy samples. SAC's critic only
  /// sees the stochastic policy's states and actions, so the mean action's own closed loop (its limit cycles in
  /// front of obstacles, rated far above what they earn) is never corrected by a TD target; these episodes put its
  /// states and actions into the replay buffers (docs/ddt-experiments.md). Their outcomes are logged
  /// apart in the learning curve ("train_mean").
  double mean_rollouts = 0;
  /// The n of the n-step returns stored from mean-action episodes (0 = n_step). Bootstrapped targets value an
  /// action as "then the stochastic policy", which escapes the mean's cycles, so a long n (e.g. the horizon: a
  /// Monte Carlo return) is what makes those rows price the mean action's own closed loop.
  int mean_rollout_n_step = 0;
  /// Behaviour cloning on the batch's demo rows (a deviation, default 0 = SAC's actor loss): the actor loss adds
  /// this weight times the mean over each group's demo rows (the demo's own transitions, demo_share of its rows) of
  /// |scale tanh(mu(s_i)) - a_i|^2, kept only where the critics rate the demo action a_i at least as high as the
  /// mean action (the Q-filter of Nair et al., ICRA 2018, as in DDPGfD-style agents). SAC's actor learns "follow
  /// the demo" only through dQ/da; the demo rows give it that function as a supervised target on all training
  /// demos, for the new demos whose mean action does not take a demo's turn (demo 44, docs/ddt-experiments.md).
  double bc_weight = 0;
  /// Which rows `bc_weight` clones: false = the demo rows toward their own actions (the default); true
  /// (`bc_rows=nearest`) = every row of the batch, rollout rows included, toward the action of the demo step nearest
  /// to the row's position (the OSIL reward's a-bar; VPAM's `coords` settings), under the same Q-filter. The demo
  /// rows never show a blocked state, so cloning them also pulls the actor into obstacles; on rollout rows the filter
  /// can refuse the pull where the critics rate the demo's action below the mean action (docs/ddt-experiments.md,
  /// development set).
  bool bc_nearest_rows = false;
  /// What a transition stores as "terminal" (no bootstrap) for an env step that ended this way.
  bool stores_terminal(bool terminated, bool truncated) const { return terminated || (timeouts_terminal && truncated); }
  /// How the imitator acts at evaluation (an evaluation-only option; checkpoints resume across it): false = the
  /// deterministic action scale * tanh(mu) (SAC's usual evaluation, the default); true = a policy sample, its noise
  /// seeded per demo and episode, so a rerun gives the same numbers (eval_policy=sample; a diagnostic of how much
  /// of the training policy's behaviour its mean keeps, docs/ddt-experiments.md).
  bool eval_sample = false;
  /// eval_policy=q-select (an evaluation-only deviation; needs the critics: after training, or `run --model` of a
  /// checkpoint): the imitator's action is the actor's mean action unless one of 32 probe moves (16 directions x
  /// 0.5 and 1 world unit, as `render --q-probe`) has a min-over-twins Q above the mean action's by more than
  /// q_select_margin; then that probe. For the new demos' stalls one step short of the goal, where the critic ranks
  /// the step into the goal first and the actor does not take it (docs/ddt-experiments.md).
  bool eval_q_select = false;
  double q_select_margin = 0.5;
  /// keep=best-val: the model keeps the actor of the learning curve's best val_demo point (the last of equals, so
  /// a flat curve keeps the final weights; a stopping point chosen on val, the test splits still held out) instead of
  /// the final one. The training is the same; checkpoints carry the kept weights.
  bool keep_best_val = false;
  /// trans4osil: the BC loss on a policy sample, as the authors' BCupdate (true), or on the evaluated mean action.
  bool bc_sample_target = false;
  int curve_points = 25;       ///< trans4osil: learning-curve points over its updates (ddt's quick run has ~26).
  int eval_every_rounds = 50;  ///< Learning-curve point every this many rounds (0: never).
  int eval_demos = 20;         ///< Per split, for the learning curve.
  double checkpoint_every_s = 300;
  json to_json() const;
};

/// The named budget presets (smoke, quick, standard, paper) for an observation/action size.
DdtConfig ddt_preset(const std::string& budget, int64_t obs_dim, int64_t act_dim);
/// A named bundle of options (`--learner-option recipe=NAME`): "obstacles" (the prior, n-step and Monte Carlo options)
/// and "obstacles-bc" (it plus end_flag=1 bc_weight=1 bc_rows=nearest, the configuration that reaches
/// single-map/obstacles/coords' target; docs/ddt.md). Throws InputError for an unknown name.
std::vector<std::pair<std::string, std::string>> ddt_recipe(const std::string& name);
/// The actor's (and the critics') optimiser of the configuration: c.optimizer at c.lr, with c.weight_decay, stepping
/// the parameters' flat buffer (ddt/flat_parameters.h).
std::unique_ptr<torch::optim::Optimizer> make_optimizer(FlatParameters& flat, const DdtConfig& c);
/// What makes a kit learner what it is, applied over a budget preset: dcrl and trans4osil get the transformer trunk,
/// cbmrl the GRU trunk, all of them dot-product scores, and the RL ones the task reward on the authors' scale.
void apply_method_preset(DdtConfig& c, Method method);

class DdtLearner : public Learner {
 public:
  DdtLearner();
  /// A kit learner with another method's preset (dcrl, cbmrl: SAC on their trunks; trans4osil overrides train()).
  explicit DdtLearner(Method method);
  ~DdtLearner() override;
  json config() const override;
  void set_budget(const Budget& budget) override;
  /// "robotics" (the MuJoCo suites) sets the robotics reward preset before the options: alpha 200, the authors'
  /// robot reward with R_task 200 (kAuthorsRobot), the baselines' task reward on that scale; "manipulation" adds the
  /// desk tasks' failure reward, -200.
  void set_domain(const std::string& domain) override;
  void set_options(const std::vector<std::pair<std::string, std::string>>& options) override;
  std::vector<LearnerOption> options() const override;
  void setup(const TaskSpaces& spaces) override;
  void train(const TrainContext& ctx) override;
  std::unique_ptr<Imitator> imitator(const Demo& demo) const override;
  json training_summary() const override;
  void save(const std::string& dir) const override;
  /// A model folder (the actor) or a training checkpoint folder (the actor and, for q_values, the critics).
  void load(const std::string& dir) override;
  std::string evaluation_actions() const override {
    if (config_.eval_q_select)
      return "deterministic: the mean action, or the best of 32 probe moves where the critics rate it above the "
             "mean action by more than " +
             std::to_string(config_.q_select_margin);
    return config_.eval_sample ? "policy samples, noise seeded per demo and episode" : "deterministic";
  }
  /// min over the twin critics of Q(obs, a; demo) for n actions (n * act_dim floats); false without critics (they
  /// come with training, or load() of a checkpoint folder).
  bool q_values(const Demo& demo, const float* obs, const std::vector<float>& actions, std::vector<float>* q) const;
  /// render --q-probe: the critics' values of probe moves along the rollout (ddt/q_probe.h).
  std::unique_ptr<StepProbe> step_probe(const Demo& demo, const Box& observation) const override;

  /// Preset override (tests, benchmarks); call before setup().
  void set_config(const DdtConfig& c);
  const DdtConfig& ddt_config() const { return config_; }
  Actor actor() const;  ///< The trained actor (also the scored and saved one).
  struct Stats {
    int64_t env_steps = 0, updates = 0, rounds = 0;
    double last_critic_loss = 0, last_actor_loss = 0, alpha = 0;
    double update_s = 0, act_s = 0, env_s = 0;  ///< Wall time in SAC updates, actor forwards, env steps + rewards.
  };
  const Stats& stats() const;

  /// For benchmarks: fills n_demos buffers with random transitions and demos of `length` steps, then
  /// update_once() runs one SAC update exactly as training does.
  void prepare_synthetic(int n_demos, int length, uint64_t seed);
  void update_once();

  struct State;  // opaque

 protected:
  /// For learners that train their actor their own way (trans4osil): the trained actor becomes the one saved,
  /// scored and summarised.
  void set_trained_actor(Actor actor, const Stats& stats);

 private:
  void apply_options();
  Method method_ = kDdt;
  DdtConfig config_;
  bool config_fixed_ = false;
  std::string domain_ = "maze";
  std::vector<std::pair<std::string, std::string>> options_;
  std::unique_ptr<State> state_;
  bool critics_loaded_ = false;  ///< load() read critics.pt (q_values works); training sets its own.
};

}  // namespace osil::ddt
