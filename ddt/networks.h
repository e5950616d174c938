// SPDX-License-Identifier: MIT
// The demonstration transformer (paper Sec. 4.2, Fig. 3, Fig. 11) as LibTorch modules, and the two trunks of the
// paper's learned baselines on the same layers: DCRL's encoder-decoder transformer and CbMRL's GRU context
// (docs/baselines.md).
//
// Shapes: a batch is grouped by demonstration. G groups (demos), each with M queries (visited states) and the
// demo's L tokens (padded to the longest demo of the batch; `pad` marks padding). Keys and values depend only on
// the demo, so they are encoded and projected once per group (G L tokens), not once per query as the authors'
// code does (G M L tokens): that is the whole speed-up, and `AttentionMode::kNaive` keeps the authors' way for the
// benchmark and the equivalence test.
//
// Ensembles: every layer holds E independent members (weights [E, ...]) evaluated by one batched matmul, and every
// activation carries a leading member dimension [E, G, M, d]. The actor has E = 1; the twin critics are one module
// with E = 2, which halves the number of operator calls per update (at the quick size the update is dominated by
// LibTorch's per-operator cost, not by FLOPs). The members are as independent as two separate networks.
#pragma once

#include <torch/torch.h>

#include <vector>

namespace osil::ddt {

/// What reads the demo. Every trunk maps (visited states, demo) to features [E, G, M, out_dim()].
enum class Trunk {
  /// DDT's demonstration transformer (paper Fig. 11): keys from the state encoder shared with the query, values from
  /// the state-action encoder, N demo-attention layers.
  kDemoTransformer,
  /// DCRL's and Trans4OSIL's encoder-decoder transformer, as the DDT authors built it (`use_transformer`): demo
  /// tokens through a token embedding, K post-norm self-attention layers over them (padding masked) and a final
  /// layer norm; then N cross-attention layers from the embedded query [s, g] to that memory. g, the goal row, is
  /// the demo's last real step [s_T, a_T]. Dot-product scores, no positional encoding.
  kTransformer,
  /// CbMRL's context (`use_rnn_actor`): a K-layer GRU (hidden ff) over the demo's [s_i, a_i] tokens, its output at
  /// the demo's last real step mapped to z = tanh(W h + b) [d]; features concat(E([s, g]), z) [2d].
  kGru,
};
/// The demo tokens of the kTransformer trunk.
enum class DemoTokens {
  kStateGoal,    ///< [s_i, g], one embedding shared with the query (the DDT authors' code: demo actions dropped).
  kStateAction,  ///< [s_i, a_i] with an embedding of its own (DCRL's original inputs).
};
std::string to_string(Trunk t);
std::string to_string(DemoTokens t);

struct NetDef {
  int64_t obs_dim = 10, act_dim = 2;
  Trunk trunk = Trunk::kDemoTransformer;
  DemoTokens demo_tokens = DemoTokens::kStateGoal;  ///< kTransformer only.
  int64_t d_model = 128;                            ///< Embedding width (paper: 128).
  int64_t heads = 4;  ///< Attention heads (the authors' 64 heads of width 2 are pathological for BLAS).
  int64_t ff = 256;   ///< Feed-forward width (paper: 256 hidden units).
  /// K (paper: actor 3, critic 4): token-encoder depth (kDemoTransformer, kGru's query encoder), self-attention
  /// layers over the demo (kTransformer), GRU layers (kGru).
  int64_t encoder_layers = 3;
  int64_t attention_layers = 6;  ///< N (paper: actor 6, critic 4): demo- or cross-attention layers (not kGru).
  double action_scale = 1.2;     ///< a = scale * tanh(u) (the authors' 1.2; the env clips to [-1, 1]).
  /// true: the demonstration transformer (keys from the state encoder shared with the query). false: the
  /// "standard transformer" ablation (paper Fig. 8a): a separate query encoder, keys = values = encoded
  /// state-action tokens, so matching the visited state to expert states is not built in.
  bool demo_keys = true;
  int64_t members = 1;  ///< Ensemble size E: 1 for the actor, 2 for the twin critics.
  /// false: scaled dot-product scores q.k / sqrt(d_head) (the paper). true: the "tied-distance" option, scores
  /// -|W c - W k|^2 / sqrt(d_head) with one projection W shared by query and keys, which makes the first layer a
  /// soft nearest neighbour in the shared encoder's feature space from initialisation (a deviation; the quick and
  /// standard presets' default, docs/fidelity.md).
  bool tied_distance = false;
  /// Critic only. false: each of the E critics has its own trunk (the paper's two critics). true: the twin critics
  /// share one trunk (state and value encoders, demo attention) and keep their own heads after the action joins,
  /// as image-based SAC shares its encoder between the twins; the trunk is the update's largest cost, so this
  /// halves the critic's cost (a deviation, `critic_trunk=shared`; the quick and standard presets' default).
  bool shared_trunk = false;
  /// true: observations are mapped to [-1, 1] per dimension by the observation box [obs_low, obs_high] before
  /// every encoder (query, keys, values), so a 5-unit ray and a 12-unit coordinate enter on one scale; the bounds
  /// are stored with the weights. false: raw values, as the paper and the authors' code (`obs_norm=box`).
  bool normalize_obs = false;
  std::vector<float> obs_low, obs_high;  ///< The observation box (obs_dim each) when normalize_obs.
  /// > 0: every attention logit gets -position_prior * |p - p_i|^2, with p the visited state's position and p_i the
  /// demo step's, both read raw from the observation dimensions `position_dims` [world units]: a nearest-demo-state
  /// prior on position alone, so that rays changed by an obstacle do not move the attention off the agent's place
  /// on the demo (a deviation, `position_prior=<1/units^2>`; 0 is the paper's attention).
  double position_prior = 0;
  std::vector<int64_t> position_dims;
  /// Dropout probability in every training forward (paper Fig. 11's "dropout"; the authors' 0.1 on the attention
  /// weights and on every residual branch, in the update -- targets included -- and in the policy-sample rollouts;
  /// the learner's mean-action rollouts act without it, as evaluation does). 0: none (the smoke, quick and standard
  /// presets; the paper preset has 0.1). Masks come from the network's DropoutSource (below).
  double dropout = 0;
  /// true: every value token [s_i, a_i] gets a third part, 1 on the demo's last step and 0 elsewhere, so that the
  /// network can tell "the goal is one action past this state" from "the demo goes on from here" (a deviation,
  /// `end_flag=1`, for the new demos' stalls one step short of their goal: docs/ddt-experiments.md, D; the
  /// authors' critic reads the last demo row as a goal input, their actor does not).
  bool end_flag = false;
  /// > 0: this many post-norm self-attention layers over the demo's value tokens, after the value encoder, so that
  /// each value carries context from the rest of the demo (where it goes next, where it ends) -- the authors'
  /// critic's 4-layer transformer encoder over its demo tokens (a fidelity option, `critic_value_attention=N`; 0,
  /// the default, is the per-token value encoder of paper Fig. 11). Dot-product scores, padding masked. Torch path
  /// only (the FastActor refuses it), so the learner offers it for the critic.
  int64_t value_attention_layers = 0;
  /// The width of the trunk's features: 2 d_model for kGru ([query, context]), d_model otherwise.
  int64_t out_dim() const { return trunk == Trunk::kGru ? 2 * d_model : d_model; }
};

/// Where a network's dropout masks come from. The learner points `generator` at its own generator for training,
/// so that a run is reproducible and resumes exactly; a network without one (loaded for evaluation, rendering or a
/// Q probe) or in eval() mode applies no dropout, as the authors evaluate.
struct DropoutSource {
  double p = 0;
  at::Generator* generator = nullptr;
  /// x with each element zeroed with probability p and the rest scaled by 1 / (1 - p), when active.
  torch::Tensor apply(const torch::Tensor& x, bool training) const;
};
using DropoutPtr = std::shared_ptr<DropoutSource>;

/// E independent linear maps y_e = x_e W_e^T + b_e as one batched matmul. x: [E, ..., in] -> [E, ..., out].
/// Weight [E, out, in] (member e's slice is laid out as torch::nn::Linear's weight); initialised as nn::Linear.
struct LinearEImpl : torch::nn::Module {
  LinearEImpl(int64_t members, int64_t in, int64_t out);
  torch::Tensor forward(const torch::Tensor& x);
  torch::Tensor weight, bias;  ///< [E, out, in], [E, out]
};
TORCH_MODULE(LinearE);

/// Layer norm over the last dimension with a per-member affine map. x: [E, ..., d].
struct LayerNormEImpl : torch::nn::Module {
  LayerNormEImpl(int64_t members, int64_t d);
  torch::Tensor forward(const torch::Tensor& x);
  torch::Tensor weight, bias;  ///< [E, d]
};
TORCH_MODULE(LayerNormE);

enum class AttentionMode { kGrouped, kNaive };

/// Token-wise encoder (paper Fig. 11): Linear + LeakyReLU, then K - 1 blocks x = LN(x + FFN(x)). x: [E, ..., in].
struct TokenEncoderImpl : torch::nn::Module {
  TokenEncoderImpl(int64_t in, const NetDef& def, DropoutPtr dropout);
  torch::Tensor forward(const torch::Tensor& x);
  DropoutPtr dropout;  ///< The trunk's (never null).
  LinearE input{nullptr};
  std::vector<LinearE> ff1, ff2;
  std::vector<LayerNormE> norms;
};
TORCH_MODULE(TokenEncoder);

/// Squared distances between every query and every demo token of its group: a [G, M, P], b [G, L, P] -> [G, M, L]
/// (P position coordinates: the position prior's logits, bc_rows=nearest's nearest demo step).
torch::Tensor squared_distances(const torch::Tensor& a, const torch::Tensor& b);

/// What a trunk keeps of a batch of demos: keys and values projected for every attention layer, or the GRU context.
struct DemoMemory {
  std::vector<torch::Tensor> keys, values;  ///< Per layer: [E, G, heads, L, d_head].
  torch::Tensor pad;                        ///< [G, L] bool, true on padding tokens (or undefined: none).
  torch::Tensor positions;                  ///< [G, L, P] raw demo positions when the position prior is on.
  torch::Tensor goal;                       ///< [G, obs + act] the goal row (kTransformer, kGru), obs prepared.
  torch::Tensor context;                    ///< [E, G, d] z (kGru).
  /// The same memory without gradients (the SAC target computation reuses the actor's).
  DemoMemory detached() const;
};

/// Each demo's last real step [G] (long): the one before its padding, or L - 1.
torch::Tensor last_real_step(const torch::Tensor& pad, int64_t groups, int64_t length);

/// One demo-attention layer: c = LN(c + MHA(c, K, V)); c = LN(c + FFN(c)). The fusion "c_k = c_{k-1} (+) v''".
struct DemoAttentionImpl : torch::nn::Module {
  DemoAttentionImpl(const NetDef& def, DropoutPtr dropout);
  /// Projects this layer's keys and values: [E, G, L, d] -> [E, G, h, L, d_head].
  std::pair<torch::Tensor, torch::Tensor> project(const torch::Tensor& keys, const torch::Tensor& values);
  /// c: [E, G, M, d]; k, v: this layer's projections.
  /// bias: [G, M, L] added to every head's logits (or undefined: none).
  torch::Tensor forward(const torch::Tensor& c, const torch::Tensor& k, const torch::Tensor& v,
                        const torch::Tensor& pad, const torch::Tensor& bias = {});
  /// The authors' way: keys and values tiled per query before projection ([E, G, M, L, d]). Same math.
  torch::Tensor forward_naive(const torch::Tensor& c, const torch::Tensor& keys, const torch::Tensor& values,
                              const torch::Tensor& pad, const torch::Tensor& bias = {});
  /// Attention logits from projected queries [..., M, dh] and keys [..., L, dh] -> [..., M, L].
  torch::Tensor scores(const torch::Tensor& qp, const torch::Tensor& kp) const;
  /// h = LN(c + drop(out(attention))); LN(h + drop(FFN(h))): the fusion after the attention weights.
  torch::Tensor fuse(const torch::Tensor& c, const torch::Tensor& att);
  int64_t heads, d_head;
  bool tied_distance = false;
  DropoutPtr dropout;  ///< The trunk's (never null).
  LinearE q{nullptr}, k{nullptr}, v{nullptr}, out{nullptr}, ff1{nullptr}, ff2{nullptr};
  LayerNormE norm1{nullptr}, norm2{nullptr};
};
TORCH_MODULE(DemoAttention);

/// The demonstration transformer trunk shared by the actor and the critic: a state encoder shared by the query
/// (visited state) and the keys (expert states), a separate encoder of expert state-action pairs (values), and N
/// demo-attention layers attending to the same keys and values.
struct DemoTransformerImpl : torch::nn::Module {
  explicit DemoTransformerImpl(const NetDef& def);
  /// demo_states [G, L, obs], demo_actions [G, L, act], pad [G, L] (or undefined).
  DemoMemory encode_demo(const torch::Tensor& demo_states, const torch::Tensor& demo_actions, const torch::Tensor& pad);
  /// obs [G, M, obs] (the same for every member) -> [E, G, M, d].
  torch::Tensor forward(const torch::Tensor& obs, const DemoMemory& memory);
  /// Naive attention from raw demo tensors (for the benchmark and the test).
  torch::Tensor forward_naive(const torch::Tensor& obs, const torch::Tensor& demo_states,
                              const torch::Tensor& demo_actions, const torch::Tensor& pad);
  NetDef def;
  /// obs [..., obs] -> the encoders' input: (obs - center) * inv_half_range when def.normalize_obs, else obs.
  torch::Tensor prepare(const torch::Tensor& obs) const;
  /// The raw position dimensions of states [..., obs] -> [..., P] (position prior only).
  torch::Tensor positions(const torch::Tensor& states) const;
  /// The position prior's logit bias [G, M, L] for obs [G, M, obs] and demo positions [G, L, P].
  torch::Tensor position_bias(const torch::Tensor& obs, const torch::Tensor& demo_positions) const;
  torch::Tensor position_index;  ///< def.position_dims as a tensor, built once (not saved: it is in the config).
  /// The value encoder's input [G, L, obs + act (+ 1)]: prepared states, actions and, with def.end_flag, the mark of
  /// each demo's last real token (the one before its padding, or the last).
  torch::Tensor value_tokens(const torch::Tensor& states, const torch::Tensor& demo_actions,
                             const torch::Tensor& pad) const;
  /// The value encoder followed by the value self-attention layers: [G, L, obs + act (+ 1)] -> [E, G, L, d].
  torch::Tensor encode_values(const torch::Tensor& states, const torch::Tensor& demo_actions, const torch::Tensor& pad);
  /// Shared by every layer of this trunk (and the critic's head); its generator is set by the learner.
  DropoutPtr dropout;

  torch::Tensor obs_center, obs_inv_half_range;  ///< Buffers [obs] (registered only when def.normalize_obs).
  TokenEncoder state_encoder{nullptr}, value_encoder{nullptr};
  TokenEncoder query_encoder{nullptr};  ///< The standard-transformer ablation; kTransformer state-action; kGru.
  /// obs [G, M, obs] (and the goal rows [G, obs + act] for kTransformer and kGru) -> [E, G, M, d].
  torch::Tensor encode_query(const torch::Tensor& obs, const torch::Tensor& goal = {});
  std::vector<DemoAttention> layers;
  /// def.value_attention_layers self-attention layers over the values; kTransformer: its K encoder layers.
  std::vector<DemoAttention> value_layers;
  LayerNormE memory_norm{nullptr};   ///< kTransformer: the encoder stack's final norm.
  LayerNormE final_norm{nullptr};    ///< Not kGru.
  std::vector<torch::nn::GRU> grus;  ///< kGru: one per member.
  LinearE context{nullptr};          ///< kGru: h -> z.

 private:
  DemoMemory encode_transformer(const torch::Tensor& states, const torch::Tensor& demo_actions,
                                const torch::Tensor& pad);
  DemoMemory encode_gru(const torch::Tensor& states, const torch::Tensor& demo_actions, const torch::Tensor& pad);
};
TORCH_MODULE(DemoTransformer);

struct PolicySample {
  torch::Tensor action;       ///< scale * tanh(u), [G, M, act]
  torch::Tensor log_prob;     ///< [G, M]
  torch::Tensor mean_action;  ///< scale * tanh(mu), the deterministic action
};

/// Tanh-Gaussian actor (one member). obs [G, M, obs] -> actions [G, M, act].
struct ActorImpl : torch::nn::Module {
  explicit ActorImpl(const NetDef& def);
  PolicySample sample(const torch::Tensor& obs, const DemoMemory& memory, at::Generator& gen);
  /// The same with the standard-normal noise given ([G, M, act]): the reference FastActor::sample is checked against.
  PolicySample sample_with_noise(const torch::Tensor& obs, const DemoMemory& memory, const torch::Tensor& eps);
  torch::Tensor deterministic(const torch::Tensor& obs, const DemoMemory& memory);
  /// features [1, G, M, d] (the trunk's output) -> mu, log std [G, M, act].
  std::pair<torch::Tensor, torch::Tensor> heads(const torch::Tensor& features);
  /// u = mu + std * eps, a = scale tanh(u), and its log-probability.
  PolicySample squash(const torch::Tensor& mu, const torch::Tensor& log_std, const torch::Tensor& eps);
  NetDef def;
  DemoTransformer trunk{nullptr};
  LinearE mu{nullptr}, log_std{nullptr};
};
TORCH_MODULE(Actor);

/// Q(s, a; demo) of each of def.members critics: the same trunk, the action joined after the attention (as the
/// authors do). obs [G, M, obs], action [G, M, act] -> Q [E, G, M]. With def.shared_trunk the trunk has one member
/// and its features [1, G, M, d] feed all E heads.
struct CriticImpl : torch::nn::Module {
  explicit CriticImpl(const NetDef& def);
  torch::Tensor forward(const torch::Tensor& obs, const torch::Tensor& action, const DemoMemory& memory);
  /// Q from the trunk's features: forward(obs, a, m) == head(trunk(obs, m), a). The actor loss needs dQ/da only,
  /// and the action joins after the trunk, so its trunk pass can run without gradients.
  torch::Tensor head(const torch::Tensor& features, const torch::Tensor& action);
  NetDef def;
  DemoTransformer trunk{nullptr};
  LinearE join{nullptr}, ff1{nullptr}, ff2{nullptr}, value{nullptr};
  LayerNormE norm{nullptr};
};
TORCH_MODULE(Critic);

/// One compute thread: torch's intra-op pool and OpenBLAS's own pthread pool (Debian's LibTorch uses
/// libopenblas0-pthread, which ignores torch::set_num_threads; two spinning pools on 2 vCPUs measured 2-3x slower).
void use_one_thread();

/// Keeps memory that a training frees for its next update instead of returning it to the kernel. glibc's defaults
/// give large blocks back (mmap'ed tensors, a trimmed heap top) and fault them in again, zero-filled, at the next
/// use. A long training rarely paid it (its early large frees raise glibc's dynamic thresholds), but a short
/// benchmark did, up to 4x per update on MuJoCo shapes (docs/performance.md). The math is unchanged; resident memory
/// stays at the peak. It sets glibc's thresholds for the whole process.
void retain_freed_memory();

/// Copies parameters and buffers (targets := sources).
void hard_update(torch::nn::Module& target, const torch::nn::Module& source);

}  // namespace osil::ddt
