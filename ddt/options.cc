// SPDX-License-Identifier: MIT
#include "ddt/options.h"

#include <cstdio>

#include "ddt/ddt_learner.h"
#include "suites/core/error.h"

namespace osil::ddt {
namespace {

using Set = std::function<void(DdtConfig&, const std::string& what, const std::string& value)>;

std::string range_text(double lo, double hi) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%g, %g]", lo, hi);
  return buf;
}

OptionDef integer(const char* name, double lo, double hi, unsigned methods, const char* help,
                  std::function<void(DdtConfig&, int64_t)> set) {
  return {
      name, "integer in " + range_text(lo, hi), methods, help,
      [=](DdtConfig& c, const std::string& what, const std::string& v) { set(c, parse_integer_in(what, v, lo, hi)); }};
}

OptionDef number(const char* name, double lo, double hi, unsigned methods, const char* help,
                 std::function<void(DdtConfig&, double)> set) {
  return {
      name, "number in " + range_text(lo, hi), methods, help,
      [=](DdtConfig& c, const std::string& what, const std::string& v) { set(c, parse_number_in(what, v, lo, hi)); }};
}

OptionDef choice(const char* name, std::vector<std::string> choices, unsigned methods, const char* help,
                 std::function<void(DdtConfig&, const std::string&)> set) {
  return {name, join(choices, " | "), methods, help, [=](DdtConfig& c, const std::string& what, const std::string& v) {
            for (const std::string& x : choices)
              if (v == x) return set(c, v);
            throw InputError(what + "=" + v + " must be one of: " + join(choices, ", "));
          }};
}

// Both networks at once (the sizes are the same for the actor and the critic at every preset).
void both(DdtConfig& c, const std::function<void(NetDef&)>& f) {
  f(c.actor);
  f(c.critic);
}

std::vector<OptionDef> make_options() {
  const unsigned all = kAllMethods, sac = kSacMethods;
  return {
      // The run's length and batches.
      integer("env_steps", 1, 1e10, all,
              "environment steps of training (trans4osil: no env; its updates = env_steps * updates_per_step)",
              [](DdtConfig& c, int64_t v) { c.env_steps = v; }),
      number("updates_per_step", 0, 64, all, "gradient updates per environment step",
             [](DdtConfig& c, double v) { c.updates_per_step = v; }),
      integer("batch", 2, 65536, all, "rows per update, over all demos of the batch",
              [](DdtConfig& c, int64_t v) { c.batch = v; }),
      integer("demos_per_batch", 1, 1024, all, "demos in each batch (paper: 6)",
              [](DdtConfig& c, int64_t v) { c.demos_per_batch = static_cast<int>(v); }),
      number("demo_share", 0, 1, sac, "share of each demo's rows taken from its demonstration (paper: 0.2)",
             [](DdtConfig& c, double v) { c.demo_share = v; }),
      integer("num_envs", 1, 4096, sac, "training episodes stepped together",
              [](DdtConfig& c, int64_t v) { c.num_envs = static_cast<int>(v); }),
      integer("warmup_steps", 0, 1e9, sac, "environment steps before the first update",
              [](DdtConfig& c, int64_t v) { c.warmup_steps = v; }),
      integer("buffer_per_demo", 16, 1e8, sac, "replay rows per demo",
              [](DdtConfig& c, int64_t v) { c.buffer_per_demo = v; }),
      number("start_noise", -1, 0.5, sac, "training start noise in the setting's units; < 0: the setting's own",
             [](DdtConfig& c, double v) { c.start_noise = v; }),
      integer("curriculum", 0, 1, sac, "1: the authors' failure-rate sampler over demos",
              [](DdtConfig& c, int64_t v) { c.curriculum = v == 1; }),
      // The optimiser.
      choice("optimizer", {"adam", "rmsprop"}, all, "the paper's RMSprop or Adam (quick, standard)",
             [](DdtConfig& c, const std::string& v) { c.optimizer = v; }),
      number("lr", 1e-7, 1, all, "learning rate of every optimiser", [](DdtConfig& c, double v) { c.lr = v; }),
      // SAC.
      number("gamma", 0, 1, sac, "discount", [](DdtConfig& c, double v) { c.gamma = v; }),
      number("target_entropy", -100, 100, sac, "SAC's target entropy [nats] (default -|A|)",
             [](DdtConfig& c, double v) { c.target_entropy = v; }),
      choice("timeouts", {"bootstrap", "terminal"}, sac,
             "time-outs in the TD target: bootstrapped, or the authors' terminal",
             [](DdtConfig& c, const std::string& v) { c.timeouts_terminal = v == "terminal"; }),
      integer("n_step", 1, 100, sac, "n-step returns in the replay rows (1: SAC's one-step target)",
              [](DdtConfig& c, int64_t v) { c.n_step = static_cast<int>(v); }),
      number("mean_rollouts", 0, 1, sac, "share of training episodes acting with the deterministic mean action",
             [](DdtConfig& c, double v) { c.mean_rollouts = v; }),
      integer("mean_rollout_n_step", 0, 100000, sac, "the n of the mean-action episodes' returns (0: n_step)",
              [](DdtConfig& c, int64_t v) { c.mean_rollout_n_step = static_cast<int>(v); }),
      // The reward. DDT's OSIL reward is DDT's; the RL baselines take the task reward only.
      choice("reward", {"paper", "authors", "task", "task-authors", "authors-robot"}, kDdt,
             "ddt: paper (Eq. 3), authors (the authors' code, default), task (alpha R_task), task-authors, "
             "authors-robot (the authors' Meta-World reward, default on the MuJoCo suites)",
             [](DdtConfig& c, const std::string& v) { c.reward.variant = parse_reward_variant(v); }),
      choice("task_reward", {"task-authors", "task"}, kDcrl | kCbmrl,
             "task-authors: (+100 goal, -20 death) / 10 (default, the authors' baselines); task: +-100",
             [](DdtConfig& c, const std::string& v) { c.reward.variant = parse_reward_variant(v); }),
      number("alpha", 0, 1e6, kDdt, "task-reward scale of Eq. 3", [](DdtConfig& c, double v) { c.reward.alpha = v; }),
      number("eta", 0, 1e6, kDdt, "clip of the OSIL distance penalty",
             [](DdtConfig& c, double v) { c.reward.eta = v; }),
      choice("progress_bonus_at", {"end", "termination"}, kDdt,
             "where the authors' progress bonus is paid: every episode end, or success and death only",
             [](DdtConfig& c, const std::string& v) { c.reward.bonus_on_timeout = v == "end"; }),
      number("disturbed_episodes", 0, 1, sac,
             "share of training episodes with the setting's disturbance on (default 1; the authors' Meta-World: 0.1)",
             [](DdtConfig& c, double v) { c.disturbed_episodes = v; }),
      integer("stall_end", 0, 1000, kDdt, "end stalled training episodes as deaths after this many steps (0: off)",
              [](DdtConfig& c, int64_t v) { c.stall_end = static_cast<int>(v); }),
      number("bc_weight", 0, 1e4, kDdt, "Q-filtered behaviour cloning in the actor loss (0: off)",
             [](DdtConfig& c, double v) { c.bc_weight = v; }),
      choice("bc_rows", {"demo", "nearest"}, kDdt, "which rows bc_weight clones",
             [](DdtConfig& c, const std::string& v) { c.bc_nearest_rows = v == "nearest"; }),
      {"recipe", "obstacles | obstacles-bc | mujoco | manipulation", kDdt,
       "a named bundle of options, expanded in its place (mujoco, manipulation: DDT's leaderboard rows there)",
       nullptr},
      // The networks.
      integer("d_model", 4, 4096, all, "embedding width",
              [](DdtConfig& c, int64_t v) { both(c, [&](NetDef& n) { n.d_model = v; }); }),
      integer("heads", 1, 256, all, "attention heads",
              [](DdtConfig& c, int64_t v) { both(c, [&](NetDef& n) { n.heads = v; }); }),
      integer("ff", 4, 16384, all, "feed-forward width (cbmrl: the GRU's hidden size)",
              [](DdtConfig& c, int64_t v) { both(c, [&](NetDef& n) { n.ff = v; }); }),
      integer("encoder_layers", 1, 64, all,
              "K: token-encoder depth (ddt), self-attention layers (dcrl, trans4osil), GRU layers (cbmrl)",
              [](DdtConfig& c, int64_t v) { both(c, [&](NetDef& n) { n.encoder_layers = v; }); }),
      integer("attention_layers", 1, 64, all, "N: demo-attention (ddt) or cross-attention layers",
              [](DdtConfig& c, int64_t v) { both(c, [&](NetDef& n) { n.attention_layers = v; }); }),
      number("dropout", 0, 0.9, all, "dropout in every training forward",
             [](DdtConfig& c, double v) { both(c, [&](NetDef& n) { n.dropout = v; }); }),
      choice("obs_norm", {"raw", "box"}, all, "observations raw, or mapped to [-1, 1] by the observation box",
             [](DdtConfig& c, const std::string& v) { both(c, [&](NetDef& n) { n.normalize_obs = v == "box"; }); }),
      choice("critic_trunk", {"separate", "shared"}, sac, "the twin critics on their own trunks or one",
             [](DdtConfig& c, const std::string& v) { c.critic.shared_trunk = v == "shared"; }),
      choice("architecture", {"demonstration-transformer", "standard-transformer", "transformer"}, kDdt,
             "ddt's trunk: the paper's; the standard-transformer ablation; transformer: dcrl's encoder-decoder "
             "(paper Fig. 8a 'DDT using Transformer')",
             [](DdtConfig& c, const std::string& v) {
               both(c, [&](NetDef& n) {
                 n.trunk = v == "transformer" ? Trunk::kTransformer : Trunk::kDemoTransformer;
                 n.demo_keys = v == "demonstration-transformer";
                 if (v == "transformer") n.tied_distance = false;
               });
             }),
      choice("attention_scores", {"dot-product", "tied-distance"}, kDdt, "demo-attention scores",
             [](DdtConfig& c, const std::string& v) {
               both(c, [&](NetDef& n) { n.tied_distance = v == "tied-distance"; });
             }),
      integer("end_flag", 0, 1, kDdt, "1: mark the demo's last step in every value token",
              [](DdtConfig& c, int64_t v) { both(c, [&](NetDef& n) { n.end_flag = v == 1; }); }),
      integer("critic_value_attention", 0, 64, kDdt, "self-attention layers over the critic's value tokens",
              [](DdtConfig& c, int64_t v) { c.critic.value_attention_layers = v; }),
      number("position_prior", 0, 1e4, kDdt, "nearest-demo-position prior on every attention logit [1/units^2]",
             [](DdtConfig& c, double v) { both(c, [&](NetDef& n) { n.position_prior = v; }); }),
      choice("demo_tokens", {"state-goal", "state-action"}, kDcrl | kTrans4osil,
             "the transformer's demo tokens: [s_i, g] (the DDT authors' code, default) or [s_i, a_i] (DCRL's)",
             [](DdtConfig& c, const std::string& v) {
               both(c, [&](NetDef& n) {
                 n.demo_tokens = v == "state-goal" ? DemoTokens::kStateGoal : DemoTokens::kStateAction;
               });
             }),
      choice("critic", {"same", "ddt"}, kDcrl | kCbmrl,
             "the critic's trunk: the actor's family (default) or DDT's demonstration transformer (the authors' "
             "HEAD recipe)",
             [](DdtConfig& c, const std::string& v) {
               c.critic.trunk = v == "ddt" ? Trunk::kDemoTransformer : c.actor.trunk;
               c.critic.demo_keys = true;
               c.critic.tied_distance = false;
             }),
      choice("bc_target", {"mean", "sample"}, kTrans4osil,
             "the action the BC loss compares with the demo's: the evaluated mean (default) or a policy sample "
             "(the authors' BCupdate)",
             [](DdtConfig& c, const std::string& v) { c.bc_sample_target = v == "sample"; }),
      // Evaluation and bookkeeping.
      choice("eval_policy", {"mean", "sample", "q-select"}, kDdt, "how the imitator acts at evaluation",
             [](DdtConfig& c, const std::string& v) {
               c.eval_sample = v == "sample";
               c.eval_q_select = v == "q-select";
             }),
      number("q_select_margin", 0, 1e6, kDdt, "eval_policy=q-select's margin",
             [](DdtConfig& c, double v) { c.q_select_margin = v; }),
      choice("keep", {"final", "best-val"}, sac,
             "the weights the model keeps: the final ones, or those of the learning curve's best val_demo point",
             [](DdtConfig& c, const std::string& v) { c.keep_best_val = v == "best-val"; }),
      integer("eval_every_rounds", 0, 1e9, sac, "learning-curve point every this many rounds of episodes",
              [](DdtConfig& c, int64_t v) { c.eval_every_rounds = static_cast<int>(v); }),
      integer("curve_points", 0, 10000, kTrans4osil, "learning-curve points over the run's updates",
              [](DdtConfig& c, int64_t v) { c.curve_points = static_cast<int>(v); }),
      number("checkpoint_every_s", 0, 1e9, all, "seconds between checkpoints",
             [](DdtConfig& c, double v) { c.checkpoint_every_s = v; }),
  };
}

}  // namespace

const char* method_name(Method m) {
  switch (m) {
    case kDcrl:
      return "dcrl";
    case kCbmrl:
      return "cbmrl";
    case kTrans4osil:
      return "trans4osil";
    default:
      return "ddt";
  }
}

const std::vector<OptionDef>& kit_options() {
  static const std::vector<OptionDef> options = make_options();
  return options;
}

void apply_kit_option(DdtConfig& c, Method method, const std::string& key, const std::string& value) {
  const std::string what = std::string(method_name(method)) + " option " + key;
  for (const OptionDef& o : kit_options()) {
    if (o.name != key) continue;
    if (!(o.methods & method)) {
      std::vector<std::string> takers;
      for (Method m : {kDdt, kDcrl, kCbmrl, kTrans4osil})
        if (o.methods & m) takers.push_back(method_name(m));
      throw InputError(what + " is " + join(takers, " and ") + "'s, not " + method_name(method) +
                       "'s; `osil-bench list --options " + method_name(method) + "` lists its own");
    }
    if (!o.apply) throw InputError(what + " is expanded before it is applied");  // recipe: DdtLearner expands it
    o.apply(c, what, value);
    return;
  }
  std::vector<std::string> names;
  for (const OptionDef& o : kit_options())
    if (o.methods & method) names.push_back(o.name);
  throw InputError("unknown " + std::string(method_name(method)) + " option '" + key +
                   "'; expected one of: " + join(names));
}

std::vector<LearnerOption> kit_option_list(Method method) {
  std::vector<LearnerOption> out;
  for (const OptionDef& o : kit_options())
    if (o.methods & method) out.push_back({o.name, o.values, o.help});
  return out;
}

}  // namespace osil::ddt
