// SPDX-License-Identifier: MIT
// DDT, top to bottom: presets; replay buffers (one per demo, storing no copy of the demo); the batch (grouped by
// demo); the SAC update; the training loop (rounds of episodes stepped together); checkpoints; the imitator.
#include "ddt/ddt_learner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>

#include "ddt/batch.h"
#include "ddt/checkpoint.h"
#include "ddt/curriculum.h"
#include "ddt/curve.h"
#include "ddt/flat_parameters.h"
#include "ddt/imitator.h"
#include "ddt/n_step.h"
#include "ddt/options.h"
#include "ddt/q_probe.h"
#include "ddt/stall.h"
#include "ddt/torch_file.h"
#include "suites/core/error.h"
#include "suites/core/rng.h"
#include "suites/core/rollout.h"

namespace osil::ddt {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// ---------------------------------------------------------------------------------------------------------------
// Presets. `paper` is the paper's hyper-parameters (Table 5; for a GPU). The others are sized for one CPU core;
// docs/fidelity.md lists what they change and why.

NetDef net(int64_t obs, int64_t act, int64_t d, int64_t heads, int64_t ff, int64_t enc, int64_t att) {
  NetDef n;
  n.obs_dim = obs;
  n.act_dim = act;
  n.d_model = d;
  n.heads = heads;
  n.ff = ff;
  n.encoder_layers = enc;
  n.attention_layers = att;
  return n;
}

// What the quick and standard presets change from the paper to learn within their budgets on one core, each chosen
// by 3-seed runs at the quick budget (docs/ddt-experiments.md, docs/fidelity.md): tied-distance attention scores (a
// nearest-neighbour prior: 0.83 / 0.79 against 0.70 / 0.61), Adam at 1e-3, and the twin critics on one trunk (1.4-1.65x
// the updates in the same time).
void one_core_deviations(DdtConfig& c) {
  c.actor.tied_distance = c.critic.tied_distance = true;
  c.critic.shared_trunk = true;
  c.lr = 1e-3;
}

}  // namespace

DdtConfig ddt_preset(const std::string& budget, int64_t obs, int64_t act) {
  DdtConfig c;
  c.preset = budget;
  // The authors' reward (plain distances, terminal progress bonus, /10) in every preset: at the quick budget it
  // doubles success over Eq. 3 (docs/ddt-experiments.md, 3 seeds each); `reward=paper` gives Eq. 3.
  c.reward.variant = RewardVariant::kAuthors;
  if (budget == "paper") {
    c.actor = net(obs, act, 128, 4, 256, 3, 6);
    c.critic = net(obs, act, 128, 4, 256, 4, 4);
    c.actor.dropout = c.critic.dropout = 0.1;  // the authors' rate (the paper's Fig. 11 names dropout, no rate)
    return c;  // RMSprop 5e-5, batch 256, buffer 1e5 per demo, 20M steps, 1 update per step
  }
  c.optimizer = "adam";
  if (budget == "smoke") {
    c.actor = net(obs, act, 32, 2, 64, 2, 1);
    c.critic = net(obs, act, 32, 2, 64, 2, 1);
    c.batch = 64;
    c.demos_per_batch = 4;
    c.lr = 1e-3;
    c.env_steps = 3000;
    c.warmup_steps = 200;
    c.updates_per_step = 0.25;
    c.num_envs = 4;
    c.buffer_per_demo = 2000;
    c.eval_every_rounds = 5;
    c.eval_demos = 4;
  } else if (budget == "quick") {
    c.actor = net(obs, act, 64, 4, 128, 2, 2);
    c.critic = net(obs, act, 64, 4, 128, 2, 2);
    one_core_deviations(c);
    c.batch = 256;
    c.demos_per_batch = 4;
    c.env_steps = 200000;  // ~50k updates of 22-24 ms: about 20 minutes on one core
    c.updates_per_step = 0.25;
    c.num_envs = 16;
    c.buffer_per_demo = 20000;
    c.eval_every_rounds = 25;
  } else if (budget == "standard") {
    // The quick networks and deviations trained 4x longer, with more demos per batch for the multi-map settings:
    // ~200k updates of 30-34 ms fit the 2-hour target on one core; the d = 128 trunk (113 ms) would allow only ~60k.
    c.actor = net(obs, act, 64, 4, 128, 2, 2);
    c.critic = net(obs, act, 64, 4, 128, 2, 2);
    one_core_deviations(c);
    c.batch = 256;
    c.demos_per_batch = 8;
    c.env_steps = 800000;
    c.updates_per_step = 0.25;
    c.num_envs = 16;
    c.buffer_per_demo = 50000;
    c.eval_every_rounds = 100;
  } else {
    throw InputError("DDT has no preset for budget '" + budget + "'; expected one of: " + join(budget_names()));
  }
  return c;
}

json DdtConfig::to_json() const {
  const auto n = [](const NetDef& d) {
    json j{{"d_model", d.d_model},
           {"heads", d.heads},
           {"ff", d.ff},
           {"encoder_layers", d.encoder_layers},
           {"attention_layers", d.attention_layers},
           {"action_scale", d.action_scale},
           {"architecture", d.trunk != Trunk::kDemoTransformer ? to_string(d.trunk)
                            : d.demo_keys                      ? "demonstration-transformer"
                                                               : "standard-transformer"},
           {"attention_scores", d.tied_distance ? "tied-distance" : "dot-product"}};
    if (d.trunk == Trunk::kTransformer) j["demo_tokens"] = to_string(d.demo_tokens);
    if (d.trunk == Trunk::kGru) {  // no attention; K GRU layers of width ff, a query encoder of K - 1 blocks
      j.erase("heads");
      j.erase("attention_layers");
      j.erase("attention_scores");
    }
    if (d.normalize_obs) j["observations"] = "box-normalised";  // absent = raw: older configs keep their hashes
    if (d.position_prior > 0) j["position_prior"] = {{"weight", d.position_prior}, {"dims", d.position_dims}};
    if (d.dropout > 0) j["dropout"] = d.dropout;  // absent = none: older configs keep their hashes
    if (d.end_flag) j["end_flag"] = true;         // absent = none: older configs keep their hashes
    if (d.value_attention_layers > 0) j["value_attention_layers"] = d.value_attention_layers;  // absent = none
    return j;
  };
  json critic_json = n(critic);
  if (critic.shared_trunk) critic_json["trunk"] = "shared";  // absent = separate: older configs keep their hashes
  json reward_json{{"variant", to_string(reward.variant)}, {"eta", reward.eta}, {"alpha", reward.alpha}};
  if (reward.variant == RewardVariant::kTaskAuthors)
    reward_json = {{"variant", to_string(reward.variant)},
                   {"goal", reward.goal_reward},
                   {"death", reward.death_reward},
                   {"scale", reward.scale}};
  if (reward.variant == RewardVariant::kAuthors && reward.goal_reward != 100)
    reward_json["goal"] = reward.goal_reward;  // absent = the maze's 100: older configs keep their hashes
  if (reward.variant == RewardVariant::kAuthorsRobot)
    reward_json = {{"variant", to_string(reward.variant)},
                   {"eta", reward.eta},
                   {"goal", reward.goal_reward},
                   {"progress_bonus", reward.progress_bonus},
                   {"scale", reward.scale}};
  if (reward.variant == RewardVariant::kAuthorsRobot && reward.death_reward != 0)
    reward_json["death"] = reward.death_reward;  // absent = no death (Gymnasium, Meta-World): their hashes stay
  if (reward.variant == RewardVariant::kAuthors && reward.death_reward != -20)
    reward_json["death"] = reward.death_reward;  // absent = the maze's -20: older configs keep their hashes
  if (!reward.bonus_on_timeout) reward_json["progress_bonus_at"] = "termination";  // absent = every end
  json j{{"preset", preset},
         {"network_format", kNetworkFormat},
         {"actor", n(actor)},
         {"critic", critic_json},
         {"batch", batch},
         {"demos_per_batch", demos_per_batch},
         {"demo_share", demo_share},
         {"gamma", gamma},
         {"tau", tau},
         {"optimizer", optimizer},
         {"lr", lr},
         {"init_alpha", init_alpha},
         {"target_entropy", std::isnan(target_entropy) ? json("-|A|") : json(target_entropy)},
         {"buffer_per_demo", buffer_per_demo},
         {"total_buffer", total_buffer},
         {"env_steps", env_steps},
         {"updates_per_step", updates_per_step},
         {"warmup_steps", warmup_steps},
         {"num_envs", num_envs},
         {"start", "uniform demo step + uniform noise"},
         {"start_noise", start_noise},
         {"reward", reward_json},
         {"curriculum", curriculum ? "failure-rate" : "uniform"}};
  if (timeouts_terminal) j["timeouts"] = "terminal";  // absent = bootstrapped: older configs keep their hashes
  if (stall_end > 0) j["stall_end"] = stall_end;      // absent = off
  if (disturbed_episodes < 1) j["disturbed_episodes"] = disturbed_episodes;  // absent = every episode
  if (n_step > 1) j["n_step"] = n_step;                                      // absent = one-step targets
  if (mean_rollouts > 0) j["mean_rollouts"] = mean_rollouts;                 // absent = every training episode samples
  if (mean_rollouts > 0 && mean_rollout_n_step > 0) j["mean_rollout_n_step"] = mean_rollout_n_step;  // absent = n_step
  if (bc_weight > 0) j["bc_weight"] = {{"weight", bc_weight}, {"filter", "q"}};  // absent = SAC's actor loss
  if (bc_weight > 0 && bc_nearest_rows) j["bc_weight"]["rows"] = "nearest";      // absent = the demo rows
  if (keep_best_val) j["keep"] = "best-val";                                     // absent = the final weights
  if (eval_sample) j["eval_policy"] = "sample";  // absent = the deterministic mean action
  if (eval_q_select) j["eval_policy"] = {{"name", "q-select"}, {"margin", q_select_margin}};
  if (method != kDdt) j["method"] = method_name(method);  // absent = ddt: older configs keep their hashes
  if (method == kTrans4osil) {  // offline: no critic, environment, reward or replay; its updates are ddt's
    for (const char* k : {"critic", "demo_share", "gamma", "tau", "init_alpha", "target_entropy", "buffer_per_demo",
                          "total_buffer", "warmup_steps", "num_envs", "start", "start_noise", "reward", "curriculum"})
      j.erase(k);
    j["updates"] = std::llround(static_cast<double>(env_steps) * updates_per_step);
    j["bc_target"] = bc_sample_target ? "sample" : "mean";
    j["curve_points"] = curve_points;
    if (weight_decay > 0) j["weight_decay"] = weight_decay;
  }
  return j;
}

namespace {

// Two configurations are compatible for resuming or loading when they differ at most in the run length. Older
// files have no "architecture" field: they were all the demonstration transformer.
json comparable(json j) {
  j.erase("env_steps");
  j.erase("eval_policy");     // evaluation only: training is the same
  j.erase("network_format");  // checked apart, with its own message
  for (const char* net : {"actor", "critic"})
    if (j.contains(net) && !j[net].contains("architecture")) j[net]["architecture"] = "demonstration-transformer";
  for (const char* net : {"actor", "critic"})
    if (j.contains(net) && !j[net].contains("attention_scores")) j[net]["attention_scores"] = "dot-product";
  return j;
}

// ---------------------------------------------------------------------------------------------------------------
// Replay: one ring buffer per demo. Rows hold (obs, action, reward, next_obs, terminal); the demo is implied by
// the buffer (paper Alg. 1, line 7: store the demo's index, not its copy).

struct DemoBuffer {
  int64_t capacity = 0, size = 0, head = 0;
  std::vector<float> obs, act, rew, next, term;
  void init(int64_t cap, size_t od, size_t ad) {
    capacity = cap;
    obs.assign(static_cast<size_t>(cap) * od, 0);
    next.assign(static_cast<size_t>(cap) * od, 0);
    act.assign(static_cast<size_t>(cap) * ad, 0);
    rew.assign(static_cast<size_t>(cap), 0);
    term.assign(static_cast<size_t>(cap), 0);
  }
  /// `t` is the row's stored terminal flag: 1 (no bootstrap), 0 (one-step bootstrap), or 1 - gamma^(k-1) for a
  /// k-step return (NStepQueue).
  void push(const float* o, const float* a, float r, const float* n, float t, size_t od, size_t ad) {
    const size_t i = static_cast<size_t>(head);
    std::copy(o, o + od, obs.begin() + static_cast<long>(i * od));
    std::copy(n, n + od, next.begin() + static_cast<long>(i * od));
    std::copy(a, a + ad, act.begin() + static_cast<long>(i * ad));
    rew[i] = r;
    term[i] = t;
    head = (head + 1) % capacity;
    size = std::min(size + 1, capacity);
  }
};

// The demonstration's own transitions, labelled with the same reward (the paper's 20% of each batch).
struct DemoTransitions : DemoTensors {
  DemoBuffer rows;
};

// The first `n` values of v (a buffer's filled rows: checkpoints do not carry the empty tail).
void write_binary(std::ofstream& out, const std::vector<float>& v, size_t n) {
  out.write(reinterpret_cast<const char*>(&n), sizeof n);
  out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(n * sizeof(float)));
}

// Reads up to v.size() values into v's front (older checkpoints hold the whole capacity, newer the filled rows).
void read_binary(std::ifstream& in, std::vector<float>& v, const std::string& path) {
  uint64_t n = 0;
  in.read(reinterpret_cast<char*>(&n), sizeof n);
  if (!in || n > v.size()) throw InputError("checkpoint '" + path + "' is truncated or corrupt");
  in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(float)));
  if (!in) throw InputError("checkpoint '" + path + "' is truncated or corrupt");
}

// Files written before the ensemble layers (weights [E, out, in]) have no "network_format": format 1.
void check_network_format(const json& saved, const std::string& what) {
  const int format = saved.value("network_format", 1);
  if (format != kNetworkFormat)
    throw InputError(what + " holds network format " + std::to_string(format) + "; this osil-bench reads format " +
                     std::to_string(kNetworkFormat) +
                     " (ensemble layers since 2026-12); retrain it, or use the commit "
                     "named in its run file's provenance");
}

// What a failed torch::load says: LibTorch's c10::Error without its backtrace, or the TorchScript reader's own
// errors (a damaged module file can fail in its type parser, which throws no c10::Error).
std::string torch_error_text(const std::exception& e) {
  if (const auto* c = dynamic_cast<const c10::Error*>(&e)) return c->what_without_backtrace();
  return e.what();
}

bool all_finite(const torch::nn::Module& m) {
  for (const auto& p : m.parameters())
    if (!torch::isfinite(p).all().item<bool>()) return false;
  return true;
}

void copy_parameters(const std::vector<torch::Tensor>& from, torch::nn::Module& to) {
  torch::NoGradGuard no_grad;
  const std::vector<torch::Tensor> params = to.parameters();
  for (size_t i = 0; i < params.size(); ++i) params[i].copy_(from.at(i));
}

// keep=best-val's kept actor (best_actor.pt), read for a resume and for run --model alike; throws
// std::runtime_error with the reason, which each caller words as an input error of its own kind.
std::vector<torch::Tensor> read_kept_actor(const fs::path& file, const torch::nn::Module& actor) {
  std::vector<torch::Tensor> kept;
  try {
    torch::load(kept, file.string());
  } catch (const std::exception& e) {
    throw std::runtime_error(torch_error_text(e));
  }
  if (kept.size() != actor.parameters().size()) throw std::runtime_error("the weights of another network");
  return kept;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------------
// Learner state.

struct DdtLearner::State {
  Actor actor{nullptr};
  Critic critics{nullptr}, critics_target{nullptr};  ///< The twin critics as one two-member ensemble, and targets.
  torch::Tensor log_alpha;
  FlatParameters actor_flat, critics_flat, target_flat;  ///< Their parameters in one buffer each (flat_parameters.h).
  std::unique_ptr<torch::optim::Optimizer> actor_opt, critic_opt, alpha_opt;
  at::Generator gen;
  Rng rng;
  Stats stats;
  double update_debt = 0;
  std::vector<DemoBuffer> buffers;
  std::vector<DemoTransitions> demo_rows;
  torch::Tensor position_index;  ///< The observation's position dimensions (bc_rows=nearest reads them).
  /// The curriculum's record: per demo, its last (up to) 100 training episodes, 1 = failed (the authors' window).
  std::vector<std::vector<uint8_t>> outcomes;
  json curve = json::array();
  /// c.keep_best_val: the actor's parameters at the best val_demo curve point so far, that point's score and env
  /// steps (-1 before the first point).
  std::vector<torch::Tensor> best_actor;
  double best_val = -1;
  int64_t best_env_steps = -1;
  /// Training episodes since the last learning-curve point, by condition and outcome, and the obstacles (the env's
  /// disturbance_steps) they met and passed: tells exploration (a detour never tried) from learning (tried, not
  /// kept) apart. Checkpointed, so that a resumed run logs what an uninterrupted one does.
  struct TrainingOutcomes {
    int64_t episodes[2][3] = {};  ///< [undisturbed, disturbed][success, death, time-out]
    /// Of those, the episodes started in the first quarter of their demo, by outcome: training starts are uniform
    /// over demo steps, so the tallies above hold many episodes that start near the goal; evaluation starts at step 0.
    int64_t early_starts[3] = {};
    int64_t obstacles_ahead = 0, obstacles_passed = 0;
    int64_t stall_ends = 0;  ///< c.stall_end: of the time-outs, those ended early as stalls
    int64_t unstable = 0;    ///< Of the deaths, those where the simulator blew up (MuJoCo)
    json to_json(bool with_stall_ends) const {
      const auto row = [](const int64_t* n) { return json{{"success", n[0]}, {"death", n[1]}, {"timeout", n[2]}}; };
      json j = {{"undisturbed", row(episodes[0])},
                {"disturbed", row(episodes[1])},
                {"first_quarter_starts", row(early_starts)},
                {"obstacles_ahead", obstacles_ahead},
                {"obstacles_passed", obstacles_passed}};
      if (with_stall_ends) j["stall_ends"] = stall_ends;  // absent when off: logs and checkpoints as before
      if (unstable > 0) j["unstable"] = unstable;         // absent when none, likewise
      return j;
    }
    void from_json(const json& j) {
      const char* cond[2] = {"undisturbed", "disturbed"};
      const char* out[3] = {"success", "death", "timeout"};
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 3; ++b) episodes[a][b] = j.at(cond[a]).at(out[b]).get<int64_t>();
      if (j.contains("first_quarter_starts"))  // absent in older checkpoints
        for (int b = 0; b < 3; ++b) early_starts[b] = j["first_quarter_starts"].at(out[b]).get<int64_t>();
      obstacles_ahead = j.at("obstacles_ahead").get<int64_t>();
      obstacles_passed = j.at("obstacles_passed").get<int64_t>();
      stall_ends = j.value("stall_ends", int64_t{0});
      unstable = j.value("unstable", int64_t{0});
    }
  } train_outcomes, mean_outcomes;  // the policy-sample episodes; the mean-action ones (c.mean_rollouts)

  explicit State(const DdtConfig& c, uint64_t seed) : gen(at::detail::createCPUGenerator(seed)), rng(seed) {
    torch::manual_seed(seed);  // parameter initialisation
    actor = Actor(c.actor);
    NetDef twin = c.critic;
    twin.members = 2;
    critics = Critic(twin);
    critics_target = Critic(twin);
    hard_update(*critics_target, *critics);
    // Dropout (when configured) draws its masks from the learner's generator: reproducible, checkpointed.
    for (DemoTransformer t : {actor->trunk, critics->trunk, critics_target->trunk}) t->dropout->generator = &gen;
    log_alpha = torch::full({1}, std::log(c.init_alpha), torch::requires_grad());
    actor_flat = FlatParameters(actor->parameters(), true);
    critics_flat = FlatParameters(critics->parameters(), true);
    target_flat = FlatParameters(critics_target->parameters(), false);
    actor_opt = make_optimizer(actor_flat, c);
    critic_opt = make_optimizer(critics_flat, c);
    alpha_opt =
        std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{log_alpha}, torch::optim::AdamOptions(c.lr));
  }
};

std::unique_ptr<torch::optim::Optimizer> make_optimizer(FlatParameters& flat, const DdtConfig& c) {
  return make_flat_optimizer(flat, c.optimizer, c.lr, c.weight_decay);
}

DdtLearner::DdtLearner() = default;
DdtLearner::DdtLearner(Method method) : method_(method) { apply_method_preset(config_, method_); }
DdtLearner::~DdtLearner() = default;

json DdtLearner::config() const { return config_.to_json(); }

void DdtLearner::set_config(const DdtConfig& c) {
  config_ = c;
  config_fixed_ = true;
}

Actor DdtLearner::actor() const { return state_ ? state_->actor : Actor(nullptr); }

const DdtLearner::Stats& DdtLearner::stats() const {
  static const Stats empty;
  return state_ ? state_->stats : empty;
}

namespace {

// The agent's position in the observation (the position prior and bc_rows=nearest read it): the dimensions named
// "x ..." and "y ..." [world units].
std::vector<int64_t> observation_position_dims(const TaskSpaces& spaces) {
  std::vector<int64_t> dims;
  for (size_t i = 0; i < spaces.observation.names.size(); ++i) {
    const std::string& name = spaces.observation.names[i];
    if (name.rfind("x ", 0) == 0 || name.rfind("y ", 0) == 0) dims.push_back(static_cast<int64_t>(i));
  }
  return dims;
}

}  // namespace

void DdtLearner::setup(const TaskSpaces& spaces) {
  Learner::setup(spaces);
  use_one_thread();
  retain_freed_memory();
  const int64_t od = static_cast<int64_t>(spaces.observation.dim()), ad = static_cast<int64_t>(spaces.action.dim());
  // The preset and the options were applied by set_budget / set_options; only the sizes come from the task.
  config_.actor.obs_dim = config_.critic.obs_dim = od;
  config_.actor.act_dim = config_.critic.act_dim = ad;
  const std::vector<int64_t> position_dims = observation_position_dims(spaces);
  const char* reads_position = config_.actor.position_prior > 0                   ? "position_prior"
                               : config_.bc_weight > 0 && config_.bc_nearest_rows ? "bc_rows=nearest"
                                                                                  : nullptr;
  if (reads_position && position_dims.empty())
    throw InputError(std::string("ddt option ") + reads_position +
                     " needs the agent's position in the observation (dimensions named 'x ...' and 'y ...'); "
                     "this task has none (a no-coords setting?)");
  for (NetDef* n : {&config_.actor, &config_.critic}) {
    n->obs_low = spaces.observation.low;
    n->obs_high = spaces.observation.high;
    n->position_dims = n->position_prior > 0 ? position_dims : std::vector<int64_t>{};
  }
}

// One SAC update on a batch grouped by demo (paper App. D.2; reference notes §7.2).
void sac_update(DdtLearner::State& S, const DdtConfig& c, size_t od, size_t ad, const std::string& ckpt) {
  const float target_entropy =
      std::isnan(c.target_entropy) ? -static_cast<float>(ad) : static_cast<float>(c.target_entropy);
  const int n_demos = static_cast<int>(S.buffers.size());
  {
    std::vector<int> with_data;
    for (int i = 0; i < n_demos; ++i)
      if (S.buffers[static_cast<size_t>(i)].size > 0) with_data.push_back(i);
    if (with_data.empty()) return;
    const int K = std::min<int>(c.demos_per_batch, static_cast<int>(with_data.size()));
    for (int k = 0; k < K; ++k)  // K distinct demos, partial Fisher-Yates
      std::swap(with_data[static_cast<size_t>(k)],
                with_data[static_cast<size_t>(k) + S.rng.index(with_data.size() - static_cast<size_t>(k))]);
    const int64_t M = std::max<int64_t>(2, c.batch / K);
    const int64_t m_demo = static_cast<int64_t>(std::llround(c.demo_share * static_cast<double>(M)));
    std::vector<float> o(static_cast<size_t>(K * M) * od), a(static_cast<size_t>(K * M) * ad),
        r(static_cast<size_t>(K * M)), n(static_cast<size_t>(K * M) * od), t(static_cast<size_t>(K * M));
    std::vector<const DemoTensors*> group;
    for (int k = 0; k < K; ++k) {
      const int di = with_data[static_cast<size_t>(k)];
      group.push_back(&S.demo_rows[static_cast<size_t>(di)]);
      for (int64_t m = 0; m < M; ++m) {
        const DemoBuffer& b =
            m < m_demo ? S.demo_rows[static_cast<size_t>(di)].rows : S.buffers[static_cast<size_t>(di)];
        const size_t row = static_cast<size_t>(S.rng.index(static_cast<uint64_t>(b.size)));
        const size_t dst = static_cast<size_t>(k * M + m);
        std::copy_n(b.obs.begin() + static_cast<long>(row * od), od, o.begin() + static_cast<long>(dst * od));
        std::copy_n(b.next.begin() + static_cast<long>(row * od), od, n.begin() + static_cast<long>(dst * od));
        std::copy_n(b.act.begin() + static_cast<long>(row * ad), ad, a.begin() + static_cast<long>(dst * ad));
        r[dst] = b.rew[row];
        t[dst] = b.term[row];
      }
    }
    const auto T = [&](std::vector<float>& v, int64_t w) {
      return torch::from_blob(v.data(), {K, M, w}, torch::kFloat);
    };
    const torch::Tensor obs = T(o, static_cast<int64_t>(od)), act = T(a, static_cast<int64_t>(ad));
    const torch::Tensor next = T(n, static_cast<int64_t>(od));
    const torch::Tensor rew = torch::from_blob(r.data(), {K, M}), term = torch::from_blob(t.data(), {K, M});
    const DemoBatch db = stack_demos(group);
    const torch::Tensor alpha = S.log_alpha.exp().detach();

    // The actor's demo memory, with gradients: its weights do not change during the critic step, so its detached
    // copy serves the target computation exactly.
    const DemoMemory am = S.actor->trunk->encode_demo(db.states, db.actions, db.pad);
    const DemoMemory am_fixed = am.detached();

    // Critic: y = r + gamma (1 - terminated) (min Q_target(s', a') - alpha log pi(a' | s')). Truncation bootstraps
    // (unless timeouts=terminal, the authors' rule: then the buffers store time-outs as terminal).
    torch::Tensor y;
    {
      torch::NoGradGuard guard;
      const PolicySample ns = S.actor->sample(next, am_fixed, S.gen);
      const DemoMemory mt = S.critics_target->trunk->encode_demo(db.states, db.actions, db.pad);
      const torch::Tensor qn = S.critics_target->forward(next, ns.action, mt).amin(0);  // min over the twins
      y = rew + c.gamma * (1 - term) * (qn - alpha * ns.log_prob);
    }
    // MSE(Q1, y) + MSE(Q2, y): mean over the batch per critic, summed over the two.
    const DemoMemory mc = S.critics->trunk->encode_demo(db.states, db.actions, db.pad);
    const torch::Tensor critic_loss = (S.critics->forward(obs, act, mc) - y).pow(2).mean({1, 2}).sum();
    S.critic_opt->zero_grad();
    critic_loss.backward();
    S.critic_opt->step();

    // Actor: mean(alpha log pi(a~ | s) - min Q(s, a~)), through the just-updated critics. The action joins the
    // critic after its trunk and the actor loss trains no critic weight, so the critics' trunks (demo memory and
    // query path) run without gradients: only their heads are differentiated, to carry dQ/da to the actor.
    const PolicySample ps = S.actor->sample(obs, am, S.gen);
    torch::Tensor features;
    {
      torch::NoGradGuard guard;
      features = S.critics->trunk(obs, S.critics->trunk->encode_demo(db.states, db.actions, db.pad));
    }
    const torch::Tensor q = S.critics->head(features, ps.action).amin(0);
    const torch::Tensor actor_loss = (alpha * ps.log_prob - q).mean();
    torch::Tensor actor_total = actor_loss;
    // Behaviour cloning where the critics agree (Q-filter): the demo rows toward their own actions, or
    // (bc_rows=nearest) every row toward the action of the demo step nearest to its position.
    const int64_t bc_rows = c.bc_nearest_rows ? M : m_demo;
    if (c.bc_weight > 0 && bc_rows > 0) {
      const auto rows = [&](const torch::Tensor& x) { return x.slice(1, 0, bc_rows); };  // [G, rows, ...]
      const torch::Tensor bc_features = features.slice(2, 0, bc_rows);                   // [E, G, rows, d]
      torch::Tensor target, keep;
      {
        torch::NoGradGuard guard;
        if (c.bc_nearest_rows) {
          TORCH_CHECK(S.position_index.numel() > 0, "bc_rows=nearest without position dimensions");
          torch::Tensor d2 = squared_distances(obs.index_select(2, S.position_index),
                                               db.states.index_select(2, S.position_index));  // [G, M, L]
          if (db.pad.defined()) d2 = d2.masked_fill(db.pad.unsqueeze(1), std::numeric_limits<float>::infinity());
          const torch::Tensor nearest = d2.argmin(2);  // [G, M]
          target = db.actions.gather(1, nearest.unsqueeze(-1).expand({K, M, static_cast<int64_t>(ad)}));
        } else {
          target = rows(act);
        }
        const torch::Tensor q_target = S.critics->head(bc_features, target).amin(0);
        const torch::Tensor q_mean = S.critics->head(bc_features, rows(ps.mean_action)).amin(0);
        keep = (q_target >= q_mean).to(torch::kFloat);  // [G, rows]
      }
      const torch::Tensor err = (rows(ps.mean_action) - target).pow(2).sum(-1);
      actor_total = actor_total + c.bc_weight * (keep * err).mean();
    }
    S.actor_opt->zero_grad();
    actor_total.backward();
    S.actor_opt->step();
    S.critic_opt->zero_grad();  // the actor loss left gradients in the critics' heads; they are not applied

    // Temperature: target entropy -|A|.
    const torch::Tensor alpha_loss = -(S.log_alpha * (ps.log_prob.detach() + target_entropy)).mean();
    S.alpha_opt->zero_grad();
    alpha_loss.backward();
    S.alpha_opt->step();

    soft_update(S.target_flat, S.critics_flat, c.tau);
    ++S.stats.updates;
    S.stats.last_critic_loss = critic_loss.item<double>();
    S.stats.last_actor_loss = actor_loss.item<double>();
    S.stats.alpha = alpha.item<double>();
    if (!std::isfinite(S.stats.last_critic_loss) || !std::isfinite(S.stats.last_actor_loss))
      throw std::runtime_error(std::string(method_name(c.method)) + ": non-finite loss at update " +
                               std::to_string(S.stats.updates) + " (critic " +
                               std::to_string(S.stats.last_critic_loss) + ", actor " +
                               std::to_string(S.stats.last_actor_loss) + "); the last good checkpoint is kept in " +
                               (ckpt.empty() ? std::string("(none)") : ckpt));
  }
}

// ---------------------------------------------------------------------------------------------------------------
// The training loop.

namespace {

// Checkpoints: everything a run needs to resume exactly (weights, optimisers, temperature, both random streams,
// replay buffers, the curriculum record, the learning curve and the training tallies), from the checkpoint in
// `ckpt` whose state.json (its checksums already checked) is `st`.
void load_checkpoint(DdtLearner::State& S, const DdtConfig& c, const std::string& ckpt, const json& st, int n_demos) {
  // The run length may grow between a checkpoint and its resume; nothing else may change.
  check_network_format(st.value("config", json()), "checkpoint '" + ckpt + "'");
  if (comparable(st.value("config", json())) != comparable(c.to_json()))
    throw InputError("checkpoint '" + ckpt + "' was written with another " + std::string(method_name(c.method)) +
                     " configuration; remove it to start over");
  torch::Tensor la, gen_state;
  try {
    torch::load(S.actor, (fs::path(ckpt) / "actor.pt").string());
    torch::load(S.critics, (fs::path(ckpt) / "critics.pt").string());
    torch::load(S.critics_target, (fs::path(ckpt) / "critics_target.pt").string());
    S.actor_flat.rebind();
    S.critics_flat.rebind();
    S.target_flat.rebind();
    torch::load(*S.actor_opt, (fs::path(ckpt) / "actor_opt.pt").string());
    torch::load(*S.critic_opt, (fs::path(ckpt) / "critic_opt.pt").string());
    torch::load(*S.alpha_opt, (fs::path(ckpt) / "alpha_opt.pt").string());
    torch::load(la, (fs::path(ckpt) / "log_alpha.pt").string());
    torch::load(gen_state, (fs::path(ckpt) / "generator.pt").string());
  } catch (const std::exception& e) {
    throw InputError("checkpoint '" + ckpt + "' cannot be read (" + torch_error_text(e) + "); remove it to start over");
  }
  {
    torch::NoGradGuard g;
    S.log_alpha.copy_(la);
  }
  S.stats.alpha = S.log_alpha.exp().item<double>();
  S.gen.set_state(gen_state);
  rng_from_json(st["rng"], S.rng);
  S.stats.env_steps = st["env_steps"];
  S.stats.updates = st["updates"];
  S.stats.rounds = st["rounds"];
  S.update_debt = st["update_debt"];
  if (st.contains("time_s")) {  // absent in older checkpoints: timing then restarts at the resume
    S.stats.update_s = st["time_s"].value("update", 0.0);
    S.stats.act_s = st["time_s"].value("act", 0.0);
    S.stats.env_s = st["time_s"].value("env", 0.0);
  }
  // The last update's losses, so that a run resumed at its end (run --model, eval-only) reports them; the
  // temperature is the checkpoint's own (log_alpha.pt, read below).
  if (st.contains("last_losses")) {
    S.stats.last_critic_loss = st["last_losses"].value("critic", 0.0);
    S.stats.last_actor_loss = st["last_losses"].value("actor", 0.0);
  }
  S.outcomes = st["outcomes"].get<std::vector<std::vector<uint8_t>>>();
  if (S.outcomes.size() != static_cast<size_t>(n_demos))
    throw InputError("checkpoint '" + ckpt + "' does not match the dataset (curriculum record)");
  S.curve = st["curve"];
  if (st.contains("train_outcomes")) S.train_outcomes.from_json(st["train_outcomes"]);  // absent in older checkpoints
  if (st.contains("mean_outcomes")) S.mean_outcomes.from_json(st["mean_outcomes"]);     // absent in older checkpoints
  if (st.contains("best_val")) {  // c.keep_best_val, once a curve point was scored
    try {
      S.best_actor = read_kept_actor(fs::path(ckpt) / "best_actor.pt", *S.actor);
    } catch (const std::exception& e) {
      throw InputError("checkpoint '" + ckpt + "' has a best_actor.pt that cannot be used (" + e.what() +
                       "); remove it to start over");
    }
    S.best_val = st["best_val"].at("val_success").get<double>();
    S.best_env_steps = st["best_val"].at("env_steps").get<int64_t>();
  }
  const std::string bpath = (fs::path(ckpt) / "buffers.bin").string();
  std::ifstream in(bpath, std::ios::binary);
  if (!in) throw InputError("checkpoint '" + ckpt + "' has no buffers.bin");
  for (DemoBuffer& b : S.buffers) {
    int64_t meta[3];
    in.read(reinterpret_cast<char*>(meta), sizeof meta);
    if (!in || meta[0] != b.capacity) throw InputError("checkpoint '" + bpath + "' does not match the dataset");
    if (meta[1] < 0 || meta[1] > b.capacity || meta[2] < 0 || meta[2] >= b.capacity)
      throw InputError("checkpoint '" + bpath + "' is corrupt (a buffer's size or head is out of range)");
    b.size = meta[1];
    b.head = meta[2];
    read_binary(in, b.obs, bpath);
    read_binary(in, b.act, bpath);
    read_binary(in, b.rew, bpath);
    read_binary(in, b.next, bpath);
    read_binary(in, b.term, bpath);
  }
}

void save_checkpoint(DdtLearner::State& S, const DdtConfig& c, const std::string& ckpt, size_t od, size_t ad) {
  if (ckpt.empty()) return;
  if (!all_finite(*S.actor) || !all_finite(*S.critics))
    throw std::runtime_error(std::string(method_name(c.method)) + ": a parameter became NaN or Inf at update " +
                             std::to_string(S.stats.updates) + "; the last good checkpoint is kept in " + ckpt);
  write_checkpoint_dir(ckpt, [&](const fs::path& tmp) {
    save_torch_file(S.actor, (tmp / "actor.pt").string());
    save_torch_file(S.critics, (tmp / "critics.pt").string());
    save_torch_file(S.critics_target, (tmp / "critics_target.pt").string());
    save_torch_file(*S.actor_opt, (tmp / "actor_opt.pt").string());
    save_torch_file(*S.critic_opt, (tmp / "critic_opt.pt").string());
    save_torch_file(*S.alpha_opt, (tmp / "alpha_opt.pt").string());
    save_torch_file(S.log_alpha.detach().clone(), (tmp / "log_alpha.pt").string());
    save_torch_file(S.gen.get_state(), (tmp / "generator.pt").string());
    if (!S.best_actor.empty()) save_torch_file(S.best_actor, (tmp / "best_actor.pt").string());
    {
      std::ofstream out(tmp / "buffers.bin", std::ios::binary);
      for (const DemoBuffer& b : S.buffers) {
        const int64_t meta[3] = {b.capacity, b.size, b.head};
        out.write(reinterpret_cast<const char*>(meta), sizeof meta);
        const size_t rows = static_cast<size_t>(b.size);  // rows [0, size) are filled; the ring wraps only when full
        write_binary(out, b.obs, rows * od);
        write_binary(out, b.act, rows * ad);
        write_binary(out, b.rew, rows);
        write_binary(out, b.next, rows * od);
        write_binary(out, b.term, rows);
      }
      out.close();  // a full disk shows at the last flush
      if (!out) throw InputError("cannot write checkpoint buffers in '" + tmp.string() + "'");
    }
    json st = {{"config", c.to_json()},
               {"env_steps", S.stats.env_steps},
               {"updates", S.stats.updates},
               {"rounds", S.stats.rounds},
               {"update_debt", S.update_debt},
               {"rng", rng_to_json(S.rng)},
               {"outcomes", S.outcomes},
               {"curve", S.curve},
               {"train_outcomes", S.train_outcomes.to_json(c.stall_end > 0)},
               // Time spent so far, so that a resumed run's timing covers all of its training.
               {"time_s", {{"update", S.stats.update_s}, {"act", S.stats.act_s}, {"env", S.stats.env_s}}},
               {"last_losses", {{"critic", S.stats.last_critic_loss}, {"actor", S.stats.last_actor_loss}}}};
    if (c.mean_rollouts > 0) st["mean_outcomes"] = S.mean_outcomes.to_json(c.stall_end > 0);
    if (!S.best_actor.empty()) st["best_val"] = {{"val_success", S.best_val}, {"env_steps", S.best_env_steps}};
    return st;
  });
}

}  // namespace

void DdtLearner::train(const TrainContext& ctx) {
  const DdtConfig& c = config_;
  const size_t od = spaces_.observation.dim(), ad = spaces_.action.dim();
  const std::vector<const Demo*>& demos = ctx.seen;  // the training demos: the learning curve scores these
  if (demos.empty()) throw InputError(std::string(method_name(method_)) + " needs at least one training demo");
  const std::vector<const Demo*>& tasks = demos;
  state_ = std::make_unique<State>(c, ctx.seed);
  state_->position_index = torch::tensor(observation_position_dims(spaces_), torch::kLong);
  critics_loaded_ = true;
  State& S = *state_;
  const int n_demos = static_cast<int>(tasks.size());  // buffers, demo rows and the curriculum are per task
  std::unique_ptr<Env> probe = ctx.make_env();
  const size_t sim_dim = probe->sim_dim();

  // Per-demo buffers and the demos' own transitions (replayed exactly in an undisturbed env).
  const int64_t cap = std::max<int64_t>(256, std::min(c.buffer_per_demo, c.total_buffer / n_demos));
  S.buffers.resize(static_cast<size_t>(n_demos));
  S.demo_rows.resize(static_cast<size_t>(n_demos));
  S.outcomes.assign(static_cast<size_t>(n_demos), {});
  std::vector<double> sim(sim_dim);
  for (int i = 0; i < n_demos; ++i) {
    const Demo& d = *tasks[static_cast<size_t>(i)];
    S.buffers[static_cast<size_t>(i)].init(cap, od, ad);
    DemoTransitions& dt = S.demo_rows[static_cast<size_t>(i)];
    dt.rows.init(d.length, od, ad);
    static_cast<DemoTensors&>(dt) = DemoTensors(d, static_cast<int64_t>(od), static_cast<int64_t>(ad));
    // The demo replayed from its first state in the world as demonstrated, each row labelled as a rollout's would be.
    NStepQueue queue(c.n_step, c.gamma, od, ad);
    int t = 0;
    const auto demo_action = [&](const float*, float* a) {
      probe->sim_state(sim.data());  // the state the action is taken in, for the reward
      std::copy_n(d.action(t, ad), ad, a);
    };
    const auto store = [&](const float* obs, const float* a, const StepResult& r) {
      const OsilRewardTerms rw = osil_reward(c.reward, d, sim_dim, ad, sim.data(), a, r.reward,
                                             c.reward.pays_bonus(r.terminated, r.truncated));
      // The demo ends one step short of the goal's check in some maps: its last row is then flushed as truncated.
      const bool end = r.terminated || r.truncated || t + 1 == d.length;
      queue.step(obs, a, rw.reward, r.obs, end, c.stores_terminal(r.terminated, r.truncated),
                 [&](const float* o, const float* act, float ret, const float* n, float term) {
                   dt.rows.push(o, act, ret, n, term, od, ad);
                 });
      return ++t < d.length;
    };
    run_episode(*probe, {&d, 0, 0.0, 0, false}, demo_action, store);
  }

  // Resume from a checkpoint when one is there; a corrupt one is moved aside and training starts over.
  const std::string ckpt = ctx.checkpoint_dir;
  if (const std::optional<json> state = checkpoint_to_resume(ckpt)) {
    try {
      load_checkpoint(S, c, ckpt, *state, n_demos);
    } catch (const json::exception& e) {
      throw InputError("checkpoint '" + ckpt + "' has a field of the wrong type (" + e.what() +
                       "); remove it to start over");
    }
  }

  const auto update = [&]() { sac_update(S, c, od, ad, ckpt); };

  // Learning curve: deterministic success on a few seen and validation demos, fixed episode seeds. Never a test
  // demo: the curve is what a user watches and stops on.
  const auto learning_curve_point = [&]() {
    const CurveScores scores = curve_success(ctx, S.actor, c.eval_demos, c.eval_sample);
    S.curve.push_back({{"env_steps", S.stats.env_steps},
                       {"updates", S.stats.updates},
                       {"seen_success", scores.seen_success},
                       {"val_success", scores.val_success},
                       {"critic_loss", S.stats.last_critic_loss},
                       {"actor_loss", S.stats.last_actor_loss},
                       {"alpha", S.stats.alpha},
                       {"update_s", S.stats.update_s},
                       {"act_s", S.stats.act_s},
                       {"env_s", S.stats.env_s},
                       {"train", S.train_outcomes.to_json(c.stall_end > 0)}});
    if (c.mean_rollouts > 0) S.curve.back()["train_mean"] = S.mean_outcomes.to_json(c.stall_end > 0);
    if (c.keep_best_val && scores.val_success >= S.best_val) {  // ties: the later, longer-trained actor
      S.best_actor.clear();
      for (const torch::Tensor& p : S.actor->parameters()) S.best_actor.push_back(p.detach().clone());
      S.best_val = scores.val_success;
      S.best_env_steps = S.stats.env_steps;
    }
    S.train_outcomes = {};
    S.mean_outcomes = {};
    write_curve_file(ckpt, S.curve);
  };

  // Rounds: num_envs episodes stepped together with one batched actor forward; a round ends when all have ended,
  // so checkpoints never cut an episode.
  std::vector<std::unique_ptr<Env>> envs;
  for (int e = 0; e < c.num_envs; ++e) envs.push_back(ctx.make_env());
  auto last_ckpt = Clock::now();
  // One training episode of a round.
  struct Episode {
    Env* env;
    int demo;                // its training demo, the context and the buffer it fills
    std::vector<float> obs;  // the observation its next action is chosen on
    bool acts_mean;          // c.mean_rollouts: it acts with the deterministic mean action
    NStepQueue queue;        // its rows on their way to the buffer (c.n_step)
    ProgressWatch progress;  // c.stall_end: its progress along the demo
    bool early_start;        // for the training log: started in the first quarter of its demo;
    int start_nearest = -1;  // the nearest demo step at its start,
    int reached = -1;        // and the furthest it reached
    bool active = true;
  };
  // An episode on `env`: its demo (uniform, or the authors' failure-rate sampler), a uniform start step with the
  // start noise, and the setting's disturbances. The draws keep this order: runs and checkpoints depend on it.
  const auto start_episode = [&](Env& env) {
    int di = static_cast<int>(S.rng.index(static_cast<uint64_t>(n_demos)));
    if (c.curriculum && !S.rng.bernoulli(0.1)) {
      std::vector<double> rate(static_cast<size_t>(n_demos));
      for (size_t i = 0; i < rate.size(); ++i) rate[i] = failure_rate(S.outcomes[i]);
      di = pick_by_failure_rate(rate, S.rng.uniform());
    }
    const Demo& d = *tasks[static_cast<size_t>(di)];
    EpisodeSpec spec{&d, static_cast<int>(S.rng.index(static_cast<uint64_t>(d.length))), c.start_noise, S.rng.next(),
                     true};
    if (c.disturbed_episodes < 1) spec.disturb = S.rng.bernoulli(c.disturbed_episodes);  // no draw at 1
    const bool acts_mean = c.mean_rollouts > 0 && S.rng.bernoulli(c.mean_rollouts);      // no draw when off
    const int n_step = acts_mean && c.mean_rollout_n_step > 0 ? c.mean_rollout_n_step : c.n_step;
    const float* o = env.reset(spec);
    return Episode{&env,
                   di,
                   std::vector<float>(o, o + od),
                   acts_mean,
                   NStepQueue(n_step, c.gamma, od, ad),
                   ProgressWatch(std::max(1, c.stall_end)),
                   4 * spec.start_step < d.length};
  };
  std::vector<float> obs_batch;
  while (S.stats.env_steps < c.env_steps) {
    std::vector<Episode> episodes;
    for (auto& env : envs) episodes.push_back(start_episode(*env));
    int n_active = c.num_envs;
    while (n_active > 0) {
      // One batched actor forward for the episodes still running, each with its own demo.
      std::vector<Episode*> running;
      std::vector<const DemoTensors*> group;
      obs_batch.clear();
      for (Episode& ep : episodes)
        if (ep.active) {
          running.push_back(&ep);
          group.push_back(&S.demo_rows[static_cast<size_t>(ep.demo)]);
          obs_batch.insert(obs_batch.end(), ep.obs.begin(), ep.obs.end());
        }
      const int64_t A = static_cast<int64_t>(running.size());
      torch::Tensor action, mean_action;
      const auto t_act = Clock::now();
      {
        c10::InferenceMode guard;
        const DemoBatch db = stack_demos(group);
        const DemoMemory mem = S.actor->trunk->encode_demo(db.states, db.actions, db.pad);
        const torch::Tensor obs_t = torch::from_blob(obs_batch.data(), {A, 1, static_cast<int64_t>(od)});
        const PolicySample ps = S.actor->sample(obs_t, mem, S.gen);
        action = ps.action.contiguous();
        mean_action = ps.mean_action.contiguous();
        // Mean-action episodes act as the evaluated policy does, so with dropout they need a forward without it
        // (the policy-sample episodes keep the authors' dropout in rollouts).
        const bool dropout = c.actor.dropout > 0 && c.mean_rollouts > 0;
        if (dropout && std::any_of(running.begin(), running.end(), [](const Episode* ep) { return ep->acts_mean; })) {
          S.actor->eval();
          mean_action =
              S.actor->deterministic(obs_t, S.actor->trunk->encode_demo(db.states, db.actions, db.pad)).contiguous();
          S.actor->train();
        }
      }
      const auto t_env = Clock::now();
      S.stats.act_s += std::chrono::duration<double>(t_env - t_act).count();
      for (int64_t j = 0; j < A; ++j) {
        Episode& ep = *running[static_cast<size_t>(j)];
        Env& env = *ep.env;
        const Demo& d = *tasks[static_cast<size_t>(ep.demo)];
        env.sim_state(sim.data());
        // The noise is drawn for every episode either way, so the other episodes' streams do not depend on the choice.
        const float* a = (ep.acts_mean ? mean_action : action).data_ptr<float>() + j * static_cast<int64_t>(ad);
        const StepResult& r = env.step(a);
        bool end = r.terminated || r.truncated;
        OsilRewardTerms rw = osil_reward(c.reward, d, sim_dim, ad, sim.data(), a, r.reward,
                                         c.reward.pays_bonus(r.terminated, r.truncated));
        // c.stall_end: a stalled episode ends here, this step stored as a death would be.
        const bool stall_ended = c.stall_end > 0 && !end && ep.progress.stalled_after(rw.nearest);
        if (stall_ended) {
          rw = osil_reward(c.reward, d, sim_dim, ad, sim.data(), a, -1.0, c.reward.pays_bonus(true, false));
          end = true;
        }
        DemoBuffer& buffer = S.buffers[static_cast<size_t>(ep.demo)];
        ep.queue.step(ep.obs.data(), a, rw.reward, r.obs, end,
                      stall_ended || c.stores_terminal(r.terminated, r.truncated),
                      [&](const float* o, const float* act_row, float ret, const float* next, float term) {
                        buffer.push(o, act_row, ret, next, term, od, ad);
                      });
        if (ep.start_nearest < 0) ep.start_nearest = rw.nearest;
        ep.reached = std::max(ep.reached, rw.nearest);
        ep.obs.assign(r.obs, r.obs + od);
        if (!end) continue;
        ep.active = false;
        --n_active;
        std::vector<uint8_t>& o = S.outcomes[static_cast<size_t>(ep.demo)];
        o.push_back(r.info.success ? 0 : 1);
        if (o.size() > 100) o.erase(o.begin());
        State::TrainingOutcomes& to = ep.acts_mean ? S.mean_outcomes : S.train_outcomes;
        const int outcome = r.info.success ? 0 : r.terminated ? 1 : 2;
        ++to.episodes[env.disturbances() > 0 ? 1 : 0][outcome];
        if (ep.early_start) ++to.early_starts[outcome];
        to.stall_ends += stall_ended;
        to.unstable += r.info.unstable;
        for (int step : env.disturbance_steps())
          if (ep.start_nearest <= step + 2) {  // not already behind the agent at its start
            ++to.obstacles_ahead;
            to.obstacles_passed += r.info.success || ep.reached >= step + 3;
          }
      }
      S.stats.env_steps += A;
      const auto t_update = Clock::now();
      S.stats.env_s += std::chrono::duration<double>(t_update - t_env).count();
      if (S.stats.env_steps >= c.warmup_steps) {
        S.update_debt += static_cast<double>(A) * c.updates_per_step;
        while (S.update_debt >= 1.0) {
          update();
          S.update_debt -= 1.0;
        }
      }
      S.stats.update_s += std::chrono::duration<double>(Clock::now() - t_update).count();
    }
    ++S.stats.rounds;
    if (c.eval_every_rounds > 0 && S.stats.rounds % c.eval_every_rounds == 0) learning_curve_point();
    if (ctx.progress) {
      char note[160];
      std::snprintf(note, sizeof note, "steps %lld updates %lld q-loss %.3g alpha %.3g",
                    static_cast<long long>(S.stats.env_steps), static_cast<long long>(S.stats.updates),
                    S.stats.last_critic_loss, S.stats.alpha);
      ctx.progress->training(std::min(1.0, double(S.stats.env_steps) / double(c.env_steps)), note);
    }
    if (std::chrono::duration<double>(Clock::now() - last_ckpt).count() >= c.checkpoint_every_s) {
      save_checkpoint(S, c, ckpt, od, ad);
      last_ckpt = Clock::now();
    }
  }
  learning_curve_point();
  save_checkpoint(S, c, ckpt, od, ad);  // the final weights: a longer run resumes from them
  if (c.keep_best_val && !S.best_actor.empty()) {
    // The model (save()) and every evaluation take the kept weights; the checkpoint keeps them in best_actor.pt.
    copy_parameters(S.best_actor, *S.actor);
    S.curve.back()["kept"] = {{"val_success", S.best_val}, {"env_steps", S.best_env_steps}};
    write_curve_file(ckpt, S.curve);
  }
}

void DdtLearner::prepare_synthetic(int n_demos, int length, uint64_t seed) {
  state_ = std::make_unique<State>(config_, seed);
  state_->position_index = torch::tensor(observation_position_dims(spaces_), torch::kLong);
  const size_t od = spaces_.observation.dim(), ad = spaces_.action.dim();
  Rng rng(seed);
  state_->buffers.resize(static_cast<size_t>(n_demos));
  state_->demo_rows.resize(static_cast<size_t>(n_demos));
  std::vector<float> o(od), a(ad), n(od);
  for (int d = 0; d < n_demos; ++d) {
    DemoBuffer& b = state_->buffers[static_cast<size_t>(d)];
    DemoTransitions& dt = state_->demo_rows[static_cast<size_t>(d)];
    b.init(4096, od, ad);
    dt.rows.init(length, od, ad);
    for (int i = 0; i < 4096 + length; ++i) {
      for (auto& x : o) x = static_cast<float>(rng.uniform(-5, 5));
      for (auto& x : n) x = static_cast<float>(rng.uniform(-5, 5));
      for (auto& x : a) x = static_cast<float>(rng.uniform(-1, 1));
      (i < 4096 ? b : dt.rows).push(o.data(), a.data(), static_cast<float>(rng.uniform()), n.data(), false, od, ad);
    }
    dt.states = torch::from_blob(dt.rows.obs.data(), {length, static_cast<int64_t>(od)}).clone();
    dt.actions = torch::from_blob(dt.rows.act.data(), {length, static_cast<int64_t>(ad)}).clone();
  }
}

void DdtLearner::update_once() { sac_update(*state_, config_, spaces_.observation.dim(), spaces_.action.dim(), ""); }

// ---------------------------------------------------------------------------------------------------------------
// The imitator: keys and values of its demo are encoded and projected once, for the whole episode.

namespace {

// A demo's memory in `critics`, exactly as training builds it for one demo. For q-select and q_values().
DemoMemory critic_memory(Critic critics, const Demo& demo) { return encode_one_demo(*critics->trunk, demo); }

// eval_policy=q-select: the mean action, or the best probe move where the critics rate it clearly higher.
class QSelectImitator : public Imitator {
 public:
  QSelectImitator(Actor actor, Critic critics, const Demo& demo, double margin)
      : base_(make_imitator(actor, demo, false)), critics_(std::move(critics)), margin_(margin) {
    TORCH_CHECK(critics_->def.act_dim == 2, "q-select probes planar moves (2 action dims)");
    memory_ = critic_memory(critics_, demo);
    // Row 0: the mean action (filled per step); rows 1..32: the planar probe moves.
    candidates_ = {0.0f, 0.0f};
    const std::vector<float> probes = planar_probe_moves();
    candidates_.insert(candidates_.end(), probes.begin(), probes.end());
    obs_dim_ = critics_->def.obs_dim;
  }
  void reset() override { base_->reset(); }
  void act(const float* obs, float* action) override {
    base_->act(obs, action);
    candidates_[0] = action[0], candidates_[1] = action[1];
    torch::NoGradGuard no_grad;
    const auto f = torch::kFloat32;
    const torch::Tensor o = torch::from_blob(const_cast<float*>(obs), {1, 1, obs_dim_}, f).expand({1, 33, obs_dim_});
    const torch::Tensor a = torch::from_blob(candidates_.data(), {1, 33, 2}, f);
    const torch::Tensor q = critics_->forward(o.contiguous(), a, memory_).amin(0).reshape({33}).contiguous();
    const float* qv = q.data_ptr<float>();
    int best = 0;
    for (int i = 1; i < 33; ++i)
      if (qv[i] > qv[best]) best = i;
    if (best > 0 && qv[best] > qv[0] + margin_)
      action[0] = candidates_[2 * best], action[1] = candidates_[2 * best + 1];
  }
  bool attention(std::vector<float>* weights) const override { return base_->attention(weights); }

 private:
  std::unique_ptr<Imitator> base_;
  Critic critics_;
  double margin_;
  DemoMemory memory_;
  std::vector<float> candidates_;
  int64_t obs_dim_ = 0;
};

}  // namespace

void DdtLearner::set_trained_actor(Actor actor, const Stats& stats) {
  state_ = std::make_unique<State>(config_, 0);
  state_->actor = std::move(actor);
  state_->stats = stats;
  critics_loaded_ = false;
}

namespace {
int64_t parameter_count(const torch::nn::Module& m) {
  int64_t n = 0;
  for (const auto& p : m.parameters()) n += p.numel();
  return n;
}
}  // namespace

json DdtLearner::training_summary() const {
  const Stats& s = stats();
  json parameters = json::object();
  if (state_) {
    parameters["actor"] = parameter_count(*state_->actor);
    if (method_ != kTrans4osil) parameters["critics"] = parameter_count(*state_->critics);
  }
  return {{"parameters", parameters},
          {"env_steps", s.env_steps},
          {"updates", s.updates},
          {"rounds", s.rounds},
          {"update_s", s.update_s},
          {"act_s", s.act_s},
          {"env_s", s.env_s},
          {"final_critic_loss", s.last_critic_loss},
          {"final_actor_loss", s.last_actor_loss},
          {"alpha", s.alpha}};
}

std::unique_ptr<Imitator> DdtLearner::imitator(const Demo& demo) const {
  if (!state_) throw InputError(std::string(method_name(method_)) + ": imitator() before train() or load()");
  if (config_.eval_q_select) {
    if (!critics_loaded_)
      throw InputError(
          "ddt option eval_policy=q-select needs the critics: a training checkpoint (seed_<k>.ckpt) as "
          "--model, not a model folder");
    state_->critics->eval();
    return std::make_unique<QSelectImitator>(state_->actor, state_->critics, demo, config_.q_select_margin);
  }
  return make_imitator(state_->actor, demo, config_.eval_sample);
}

void DdtLearner::save(const std::string& dir) const {
  if (!state_) throw InputError(std::string(method_name(method_)) + ": nothing to save before train() or load()");
  make_dirs(dir);
  save_torch_file(state_->actor, (fs::path(dir) / "actor.pt").string());  // the model is what is scored
  write_json_file((fs::path(dir) / "config.json").string(), config_.to_json());
  // The weights' checksum, so that load() names a truncated or bit-flipped model instead of scoring it.
  write_json_file((fs::path(dir) / "checksums.json").string(),
                  {{"actor.pt", file_checksum(fs::path(dir) / "actor.pt")}});
}

namespace {

// A network's sizes and options from its recorded configuration (DdtConfig::to_json's "actor" / "critic").
void netdef_from_json(const json& a, NetDef& n) {
  n.d_model = a.at("d_model").get<int64_t>();
  n.heads = a.value("heads", int64_t{1});  // absent for the GRU trunk
  n.ff = a.at("ff").get<int64_t>();
  n.encoder_layers = a.at("encoder_layers").get<int64_t>();
  n.attention_layers = a.value("attention_layers", int64_t{1});
  n.action_scale = a.at("action_scale").get<double>();
  const std::string architecture = a.value("architecture", std::string("demonstration-transformer"));
  if (architecture != "demonstration-transformer" && architecture != "standard-transformer" &&
      architecture != "transformer" && architecture != "gru")
    throw InputError("its architecture '" + architecture + "' is none of osil-bench's");
  n.trunk = architecture == "transformer" ? Trunk::kTransformer
            : architecture == "gru"       ? Trunk::kGru
                                          : Trunk::kDemoTransformer;
  n.demo_keys = architecture == "demonstration-transformer";
  n.demo_tokens = a.value("demo_tokens", std::string("state-goal")) == "state-action" ? DemoTokens::kStateAction
                                                                                      : DemoTokens::kStateGoal;
  n.tied_distance = a.value("attention_scores", std::string("dot-product")) == "tied-distance";
  n.normalize_obs = a.value("observations", std::string("raw")) == "box-normalised";  // bounds: in the weights
  n.shared_trunk = a.value("trunk", std::string("separate")) == "shared";
  n.dropout = a.value("dropout", 0.0);
  n.end_flag = a.value("end_flag", false);
  n.value_attention_layers = a.value("value_attention_layers", int64_t{0});
  if (n.value_attention_layers < 0 || n.value_attention_layers > 64)
    throw InputError("its value_attention_layers is outside [0, 64]");
  if (!(n.dropout >= 0 && n.dropout <= 0.9)) throw InputError("its dropout is outside [0, 0.9]");  // as the option
  n.position_prior = 0;
  n.position_dims.clear();
  if (a.contains("position_prior")) {
    n.position_prior = a.at("position_prior").at("weight").get<double>();
    n.position_dims = a.at("position_prior").at("dims").get<std::vector<int64_t>>();
    for (const int64_t i : n.position_dims)
      if (i < 0 || i >= n.obs_dim) throw InputError("its position_prior dims are outside the observation");
  }
  if (n.d_model < 1 || n.heads < 1 || n.d_model % n.heads != 0 || n.encoder_layers < 1 || n.attention_layers < 1)
    throw InputError("its network sizes are inconsistent");
}

}  // namespace

// A function try block: a recorded field of the wrong type (a hand-edited or damaged file) is named, not a crash.
void DdtLearner::load(const std::string& dir) try {
  // A model folder (config.json + actor.pt, written after training) or a training checkpoint (state.json + actor.pt).
  const fs::path cfg = fs::path(dir) / "config.json", st = fs::path(dir) / "state.json",
                 weights = fs::path(dir) / "actor.pt";
  if ((!fs::exists(cfg) && !fs::exists(st)) || !fs::exists(weights))
    throw InputError(std::string(method_name(method_)) + " model folder '" + dir +
                     "' needs actor.pt and config.json (or a checkpoint's state.json)");
  json saved;
  if (fs::exists(cfg)) {
    saved = read_json_file(cfg.string());
    const fs::path sums = fs::path(dir) / "checksums.json";
    const json recorded = fs::exists(sums) ? read_json_file(sums.string()) : json::object();  // absent: older
    if (!recorded.is_object()) throw InputError("model file '" + sums.string() + "' is not a JSON object");
    for (const auto& [name, sum] : recorded.items())
      if (!sum.is_string() || !fs::is_regular_file(fs::path(dir) / name) ||
          file_checksum(fs::path(dir) / name) != sum.get<std::string>())
        throw InputError(std::string(method_name(method_)) + " model file '" + (fs::path(dir) / name).string() +
                         "' is missing or corrupt: its checksum does not match");
  } else {
    saved = read_checkpoint_state(dir).value_or(json::object()).value("config", json());  // checks its checksums
  }
  check_network_format(saved, std::string(method_name(method_)) + " model '" + dir + "'");
  if (saved.value("method", std::string("ddt")) != method_name(method_))
    throw InputError("model '" + dir + "' was trained by " + saved.value("method", std::string("ddt")) + ", not " +
                     method_name(method_) + "; run it with --learner " + saved.value("method", std::string("ddt")));
  // The imitator needs the actor only: take its network from the model's own configuration, so a model trained with
  // any options or budget loads without repeating them. A training checkpoint also carries the critics, which
  // q_values() reads (diagnostics).
  const fs::path critic_weights = fs::path(dir) / "critics.pt";
  const bool with_critics = !fs::exists(cfg) && fs::exists(critic_weights);
  try {
    netdef_from_json(saved.at("actor"), config_.actor);
    if (config_.actor.value_attention_layers > 0)
      throw InputError("its actor has value self-attention, which only the critic supports");
    if (with_critics) netdef_from_json(saved.at("critic"), config_.critic);
  } catch (const std::exception& e) {
    throw InputError(std::string(method_name(method_)) + " model '" + dir +
                     "' has an unreadable network configuration: " + e.what());
  }
  state_ = std::make_unique<State>(config_, 0);
  state_->actor->eval();  // a loaded model acts (imitator, render, Q probes): no dropout, as the authors evaluate
  state_->critics->eval();
  try {
    torch::load(state_->actor, weights.string());  // a size mismatch (other obs/action dims) throws here
  } catch (const std::exception& e) {
    throw InputError(std::string(method_name(method_)) + " model '" + weights.string() +
                     "' cannot be read: " + torch_error_text(e));
  }
  // keep=best-val: a checkpoint's actor.pt holds the final weights, best_actor.pt the kept ones, which are scored.
  const fs::path kept = fs::path(dir) / "best_actor.pt";
  if (!fs::exists(cfg) && saved.value("keep", std::string("final")) == "best-val" && fs::exists(kept)) {
    try {
      copy_parameters(read_kept_actor(kept, *state_->actor), *state_->actor);
    } catch (const std::exception& e) {
      throw InputError(std::string(method_name(method_)) + " checkpoint '" + kept.string() +
                       "' cannot be read: " + e.what());
    }
  }
  critics_loaded_ = false;
  if (with_critics) {
    try {
      torch::load(state_->critics, critic_weights.string());
    } catch (const std::exception& e) {
      throw InputError(std::string(method_name(method_)) + " checkpoint critics '" + critic_weights.string() +
                       "' cannot be read: " + torch_error_text(e));
    }
    critics_loaded_ = true;
  }
} catch (const json::exception& e) {
  throw InputError(std::string(method_name(method_)) + " model '" + dir +
                   "' has a field of the wrong type: " + e.what());
}

bool DdtLearner::q_values(const Demo& demo, const float* obs, const std::vector<float>& actions,
                          std::vector<float>* q) const {
  if (!state_ || !critics_loaded_) return false;
  const int64_t od = config_.critic.obs_dim, ad = config_.critic.act_dim;
  const int64_t n = static_cast<int64_t>(actions.size()) / ad;
  if (n * ad != static_cast<int64_t>(actions.size()))
    throw InputError("q_values: the actions are not a whole number of " + std::to_string(ad) + "-float actions");
  torch::NoGradGuard no_grad;
  const auto f = torch::kFloat32;
  const DemoMemory m = critic_memory(state_->critics, demo);
  const torch::Tensor o = torch::from_blob(const_cast<float*>(obs), {1, 1, od}, f).expand({1, n, od}).contiguous();
  const torch::Tensor a = torch::from_blob(const_cast<float*>(actions.data()), {1, n, ad}, f).clone();
  const torch::Tensor qmin = state_->critics->forward(o, a, m).amin(0).reshape({n}).contiguous();  // min over twins
  q->assign(qmin.data_ptr<float>(), qmin.data_ptr<float>() + n);
  return true;
}

std::unique_ptr<StepProbe> DdtLearner::step_probe(const Demo& demo, const Box& observation) const {
  if (!state_ || !critics_loaded_)
    throw InputError("--q-probe: no critic loaded (give a training checkpoint, seed_<k>.ckpt, as --model)");
  return make_q_probe(*this, demo, observation);
}

std::vector<std::pair<std::string, std::string>> ddt_recipe(const std::string& name) {
  // The best three-seed configuration of single-map/obstacles/coords (development set, docs/ddt-experiments.md): the
  // position prior, 5-step returns, and a quarter of the episodes acting with the evaluated mean action and learning
  // its Monte Carlo returns. The authors' failure-rate sampler is not in it: no gain over three seeds.
  const std::vector<std::pair<std::string, std::string>> obstacles = {
      {"position_prior", "1"}, {"n_step", "5"}, {"mean_rollouts", "0.25"}, {"mean_rollout_n_step", "100"}};
  if (name == "obstacles") return obstacles;
  // The first configuration to reach the obstacle target over three seeds (development set): the end-of-demo mark
  // and Q-filtered cloning of every batch row toward the nearest demo step's action.
  if (name == "obstacles-bc") {
    auto options = obstacles;
    options.insert(options.end(), {{"end_flag", "1"}, {"bc_weight", "1"}, {"bc_rows", "nearest"}});
    return options;
  }
  // DDT's leaderboard rows on the MuJoCo suites (gymnasium, metaworld) and the desk tasks, chosen on val
  // (docs/results-mujoco.md, "How each configuration was chosen"): the progress bonus paid at termination only, the
  // actor of the best val curve point kept; on the MuJoCo suites a tenth of the training episodes disturbed, as the
  // authors train. The committed cells were run with the options themselves: the same resolved config, the same
  // cell ids.
  const std::vector<std::pair<std::string, std::string>> manipulation = {{"progress_bonus_at", "termination"},
                                                                         {"keep", "best-val"}};
  if (name == "manipulation") return manipulation;
  if (name == "mujoco") {
    std::vector<std::pair<std::string, std::string>> options = {{"disturbed_episodes", "0.1"}};
    options.insert(options.end(), manipulation.begin(), manipulation.end());
    return options;
  }
  throw InputError("unknown ddt recipe '" + name + "'; expected: obstacles, obstacles-bc, mujoco, manipulation");
}

void apply_method_preset(DdtConfig& c, Method method) {
  c.method = method;
  if (method == kDdt) return;
  // The baselines keep DDT's sizes, batches and optimiser at each budget, and none of DDT's own inductive biases:
  // their trunks score attention by dot products, and the RL ones learn from the task reward alone
  // (baselines-spec §5; docs/baselines.md).
  for (NetDef* n : {&c.actor, &c.critic}) {
    n->trunk = method == kCbmrl ? Trunk::kGru : Trunk::kTransformer;
    n->tied_distance = false;
  }
  c.reward.variant = RewardVariant::kTaskAuthors;
  if (method == kTrans4osil && c.preset == "paper") {  // the authors' BC_optim
    c.optimizer = "adam";
    c.weight_decay = 1e-4;
  }
}

void apply_domain_preset(DdtConfig& c, const std::string& domain) {
  if (domain != "robotics" && domain != "manipulation") return;
  // The paper's robotics reward (Table 5: alpha = 200) and the authors' Meta-World reward (R_task = 200, their
  // robot r_il); the RL baselines' task reward on the same scale.
  c.reward.alpha = 200;
  c.reward.goal_reward = 200;
  // Gymnasium's and Meta-World's tasks have no death; the desk tasks fail (an object off the desk, a blocker
  // touched) with the paper's -c (App. E.2), c the success reward.
  c.reward.death_reward = domain == "manipulation" ? -200 : 0;
  if (c.reward.variant == RewardVariant::kAuthors) c.reward.variant = RewardVariant::kAuthorsRobot;
}

void DdtLearner::set_domain(const std::string& domain) { domain_ = domain; }

void DdtLearner::set_budget(const Budget& budget) {
  if (!config_fixed_) {
    config_ = ddt_preset(budget.name, config_.actor.obs_dim, config_.actor.act_dim);
    apply_method_preset(config_, method_);
    apply_domain_preset(config_, domain_);
  }
  apply_options();
}

void DdtLearner::set_options(const std::vector<std::pair<std::string, std::string>>& options) {
  options_ = options;
  apply_options();
}

void DdtLearner::apply_options() {
  DdtConfig& c = config_;
  // A recipe stands for its options, in its place: options after it override it, and the resolved config (what the
  // run file records and its cell id hashes) is the one its options give one by one.
  for (const auto& [k, v] : options_) {
    if (k == "recipe" && method_ == kDdt) {
      for (const auto& [rk, rv] : ddt_recipe(v)) apply_kit_option(c, method_, rk, rv);
      continue;
    }
    apply_kit_option(c, method_, k, v);
  }
  const std::string who = method_name(method_);
  if (c.actor.d_model % c.actor.heads != 0) throw InputError(who + ": d_model must be a multiple of heads");
  if (c.bc_nearest_rows && c.bc_weight <= 0)
    throw InputError("ddt option bc_rows chooses the rows bc_weight clones: set bc_weight > 0 too");
  if (c.mean_rollout_n_step > 0 && c.mean_rollouts <= 0)
    throw InputError(who + " option mean_rollout_n_step acts on mean-action episodes only: set mean_rollouts > 0 too");
  if ((method_ == kDcrl || method_ == kCbmrl) && has_imitation_term(c.reward.variant))
    throw InputError(who + " learns from the task reward alone; its reward cannot be " + to_string(c.reward.variant));
  for (const NetDef* n : {&c.actor, &c.critic})
    if (n->trunk != Trunk::kDemoTransformer &&
        (n->tied_distance || n->position_prior > 0 || n->end_flag || n->value_attention_layers > 0))
      throw InputError(who +
                       ": attention_scores=tied-distance, position_prior, end_flag and critic_value_attention "
                       "belong to the demonstration transformer, not the " +
                       to_string(n->trunk) + " trunk");
}

std::vector<LearnerOption> DdtLearner::options() const { return kit_option_list(method_); }

OSIL_REGISTER_LEARNER(DdtLearner, "ddt", "Deep Demonstration Tracing: demonstration transformer + SAC + OSIL reward");

}  // namespace osil::ddt
