// SPDX-License-Identifier: MIT
#include "ddt/networks.h"

#include <ATen/CPUGeneratorImpl.h>
#include <dlfcn.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <cmath>

#include "suites/core/rng.h"

namespace osil::ddt {
namespace {

torch::Tensor leaky(const torch::Tensor& x) { return torch::leaky_relu(x, 0.01); }

// scores [E, G, ..., L]; pad [G, L] broadcast over the member and the middle dimensions.
torch::Tensor masked_softmax(torch::Tensor scores, const torch::Tensor& pad) {
  if (pad.defined()) {
    std::vector<int64_t> shape(static_cast<size_t>(scores.dim()), 1);
    shape[1] = pad.size(0);
    shape.back() = pad.size(1);
    scores = scores.masked_fill(pad.view(shape), -std::numeric_limits<float>::infinity());
  }
  return torch::softmax(scores, -1);
}

// [G, ..., n] -> [E, G, ..., n], the same input for every member.
torch::Tensor for_members(const torch::Tensor& x, int64_t members) {
  std::vector<int64_t> shape = x.sizes().vec();
  shape.insert(shape.begin(), members);
  return x.unsqueeze(0).expand(shape);
}

}  // namespace

std::string to_string(Trunk t) {
  switch (t) {
    case Trunk::kTransformer:
      return "transformer";
    case Trunk::kGru:
      return "gru";
    default:
      return "demonstration-transformer";
  }
}

std::string to_string(DemoTokens t) { return t == DemoTokens::kStateGoal ? "state-goal" : "state-action"; }

DemoMemory DemoMemory::detached() const {
  DemoMemory m = *this;
  for (auto& k : m.keys) k = k.detach();
  for (auto& v : m.values) v = v.detach();
  if (m.goal.defined()) m.goal = m.goal.detach();
  if (m.context.defined()) m.context = m.context.detach();
  return m;
}

torch::Tensor last_real_step(const torch::Tensor& pad, int64_t groups, int64_t length) {
  if (!pad.defined()) return torch::full({groups}, length - 1, torch::kLong);
  return pad.logical_not().sum(1).to(torch::kLong) - 1;  // padding only follows a demo's real steps
}

torch::Tensor DropoutSource::apply(const torch::Tensor& x, bool training) const {
  if (!training || p <= 0 || generator == nullptr) return x;  // no operator, no draw: bitwise the same as none
  // One 64-bit draw from the learner's generator seeds a SplitMix64 counter stream that fills the mask, 16 bits
  // per element (p rounded to a multiple of 2^-16). torch's bernoulli_ draws each element through mt19937 one by
  // one and made a standard update 1.5x slower; this keeps the masks a function of the checkpointed generator.
  uint64_t seed = 0;
  {
    at::CPUGeneratorImpl* g = at::check_generator<at::CPUGeneratorImpl>(*generator);
    std::lock_guard<std::mutex> lock(generator->mutex());
    seed = g->random64();
  }
  const uint32_t threshold = static_cast<uint32_t>(std::lround(p * 65536.0));  // drop where bits < threshold
  const float keep_scale = static_cast<float>(65536.0 / (65536.0 - threshold));
  torch::Tensor mask = torch::empty(x.sizes(), torch::kFloat);
  float* m = mask.data_ptr<float>();
  const int64_t n = mask.numel();
  for (int64_t i = 0; i < n; i += 4) {
    const uint64_t bits = mix64(seed + static_cast<uint64_t>(i / 4) * 0x9E3779B97F4A7C15ull);  // SplitMix64
    for (int64_t j = 0; j < 4 && i + j < n; ++j)
      m[i + j] = ((bits >> (16 * j)) & 0xFFFFu) < threshold ? 0.0f : keep_scale;
  }
  return x * mask;
}

LinearEImpl::LinearEImpl(int64_t members, int64_t in, int64_t out) {
  // nn::Linear's initialisation: kaiming_uniform(a = sqrt 5) = U(+-1/sqrt(in)) for the weight, the same for the bias.
  const double bound = 1.0 / std::sqrt(static_cast<double>(in));
  weight = register_parameter("weight", torch::empty({members, out, in}).uniform_(-bound, bound));
  bias = register_parameter("bias", torch::empty({members, out}).uniform_(-bound, bound));
}

torch::Tensor LinearEImpl::forward(const torch::Tensor& x) {
  std::vector<int64_t> shape = x.sizes().vec();
  const int64_t members = weight.size(0), in = weight.size(2);
  shape.back() = weight.size(1);
  return torch::baddbmm(bias.unsqueeze(1), x.reshape({members, -1, in}), weight.transpose(1, 2)).view(shape);
}

LayerNormEImpl::LayerNormEImpl(int64_t members, int64_t d) {
  weight = register_parameter("weight", torch::ones({members, d}));
  bias = register_parameter("bias", torch::zeros({members, d}));
}

torch::Tensor LayerNormEImpl::forward(const torch::Tensor& x) {
  const int64_t members = weight.size(0), d = weight.size(1);
  if (members == 1) return torch::layer_norm(x, {d}, weight[0], bias[0]);  // one fused call
  std::vector<int64_t> shape(static_cast<size_t>(x.dim()), 1);
  shape[0] = members;
  shape.back() = d;
  return torch::addcmul(bias.view(shape), torch::layer_norm(x, {d}), weight.view(shape));
}

TokenEncoderImpl::TokenEncoderImpl(int64_t in, const NetDef& def, DropoutPtr drop_source)
    : dropout(std::move(drop_source)) {
  const int64_t E = def.members;
  input = register_module("input", LinearE(E, in, def.d_model));
  for (int64_t k = 1; k < def.encoder_layers; ++k) {
    const std::string n = std::to_string(k);
    ff1.push_back(register_module("ff1_" + n, LinearE(E, def.d_model, def.ff)));
    ff2.push_back(register_module("ff2_" + n, LinearE(E, def.ff, def.d_model)));
    norms.push_back(register_module("norm_" + n, LayerNormE(E, def.d_model)));
  }
}

torch::Tensor TokenEncoderImpl::forward(const torch::Tensor& x) {
  torch::Tensor h = leaky(input(x));
  const bool t = is_training();
  for (size_t k = 0; k < ff1.size(); ++k)
    h = norms[k](h + dropout->apply(ff2[k](dropout->apply(leaky(ff1[k](h)), t)), t));
  return h;
}

DemoAttentionImpl::DemoAttentionImpl(const NetDef& def, DropoutPtr drop_source)
    : heads(def.heads), d_head(def.d_model / def.heads), dropout(std::move(drop_source)) {
  TORCH_CHECK(def.d_model % def.heads == 0, "d_model must be a multiple of heads");
  const int64_t E = def.members, d = def.d_model;
  tied_distance = def.tied_distance;
  if (!tied_distance) q = register_module("q", LinearE(E, d, d));
  k = register_module("k", LinearE(E, d, d));
  v = register_module("v", LinearE(E, d, d));
  out = register_module("out", LinearE(E, d, d));
  ff1 = register_module("ff1", LinearE(E, d, def.ff));
  ff2 = register_module("ff2", LinearE(E, def.ff, d));
  norm1 = register_module("norm1", LayerNormE(E, d));
  norm2 = register_module("norm2", LayerNormE(E, d));
}

std::pair<torch::Tensor, torch::Tensor> DemoAttentionImpl::project(const torch::Tensor& keys,
                                                                   const torch::Tensor& values) {
  const int64_t E = keys.size(0), G = keys.size(1), L = keys.size(2);
  return {k(keys).view({E, G, L, heads, d_head}).transpose(2, 3),
          v(values).view({E, G, L, heads, d_head}).transpose(2, 3)};
}

torch::Tensor DemoAttentionImpl::scores(const torch::Tensor& qp, const torch::Tensor& kp) const {
  const torch::Tensor dot = torch::matmul(qp, kp.transpose(-1, -2));  // [..., M or 1, L]
  const double root = std::sqrt(double(d_head));
  if (!tied_distance) return dot / root;
  // -|q - k|^2 = 2 q.k - |k|^2 - |q|^2; the |q|^2 term is the same for every key of a query: softmax drops it.
  return (2.0 * dot - kp.pow(2).sum(-1).unsqueeze(-2)) / root;
}

torch::Tensor DemoAttentionImpl::forward(const torch::Tensor& c, const torch::Tensor& kp, const torch::Tensor& vp,
                                         const torch::Tensor& pad, const torch::Tensor& bias) {
  const int64_t E = c.size(0), G = c.size(1), M = c.size(2);
  const torch::Tensor qp = (tied_distance ? k(c) : q(c)).view({E, G, M, heads, d_head}).transpose(2, 3);
  torch::Tensor s = scores(qp, kp);  // [E, G, h, M, L]
  if (bias.defined()) s = s + bias.unsqueeze(0).unsqueeze(2);
  torch::Tensor w = masked_softmax(s, pad);
  w = dropout->apply(w, is_training());
  return fuse(c, torch::matmul(w, vp).transpose(2, 3).reshape({E, G, M, heads * d_head}));
}

torch::Tensor DemoAttentionImpl::fuse(const torch::Tensor& c, const torch::Tensor& att) {
  const bool t = is_training();
  const torch::Tensor h = norm1(c + dropout->apply(out(att), t));
  return norm2(h + dropout->apply(ff2(dropout->apply(leaky(ff1(h)), t)), t));
}

torch::Tensor DemoAttentionImpl::forward_naive(const torch::Tensor& c, const torch::Tensor& keys,
                                               const torch::Tensor& values, const torch::Tensor& pad,
                                               const torch::Tensor& bias) {
  const int64_t E = c.size(0), G = c.size(1), M = c.size(2), L = keys.size(2), D = keys.size(3);
  // Tile the demo for every query, then project: [E, G, M, L, d] (the authors' cost).
  const torch::Tensor kt = keys.unsqueeze(2).expand({E, G, M, L, D}).contiguous();
  const torch::Tensor vt = values.unsqueeze(2).expand({E, G, M, L, D}).contiguous();
  const torch::Tensor kp = k(kt).view({E, G, M, L, heads, d_head}).permute({0, 1, 2, 4, 3, 5});  // [E,G,M,h,L,dh]
  const torch::Tensor vp = v(vt).view({E, G, M, L, heads, d_head}).permute({0, 1, 2, 4, 3, 5});
  const torch::Tensor qp = (tied_distance ? k(c) : q(c)).view({E, G, M, heads, 1, d_head});  // [E,G,M,h,1,dh]
  torch::Tensor s = scores(qp, kp);                                                          // [E,G,M,h,1,L]
  if (bias.defined()) s = s + bias.view({1, G, M, 1, 1, L});
  torch::Tensor w = masked_softmax(s, pad);
  w = dropout->apply(w, is_training());
  return fuse(c, torch::matmul(w, vp).reshape({E, G, M, heads * d_head}));
}

DemoTransformerImpl::DemoTransformerImpl(const NetDef& d)
    : def(d), dropout(std::make_shared<DropoutSource>(DropoutSource{d.dropout, nullptr})) {
  if (def.normalize_obs) {
    // Filled from the box here; a loaded model overwrites them with its own saved bounds.
    torch::Tensor center = torch::zeros({def.obs_dim}), inv = torch::ones({def.obs_dim});
    if (static_cast<int64_t>(def.obs_low.size()) == def.obs_dim &&
        static_cast<int64_t>(def.obs_high.size()) == def.obs_dim)
      for (int64_t i = 0; i < def.obs_dim; ++i) {
        const float lo = def.obs_low[static_cast<size_t>(i)], hi = def.obs_high[static_cast<size_t>(i)];
        if (!(hi > lo) || !std::isfinite(hi - lo)) continue;  // unbounded or flat: raw
        center[i] = 0.5f * (lo + hi);
        inv[i] = 2.0f / (hi - lo);
      }
    obs_center = register_buffer("obs_center", center);
    obs_inv_half_range = register_buffer("obs_inv_half_range", inv);
  }
  if (def.position_prior > 0) position_index = torch::tensor(def.position_dims, torch::kLong);
  const int64_t query_in = def.obs_dim + def.obs_dim + def.act_dim;  // [s, g]
  if (def.trunk == Trunk::kTransformer) {
    TORCH_CHECK(def.position_prior == 0 && !def.end_flag && def.value_attention_layers == 0,
                "the transformer trunk has no position prior, end flag or value attention");
    NetDef embedding = def;
    embedding.encoder_layers = 2;  // Linear + LeakyReLU and one LN(x + FFN(x)) block: the authors' 2-layer MLP
    NetDef dot = def;
    dot.tied_distance = false;
    if (def.demo_tokens == DemoTokens::kStateGoal) {
      state_encoder = register_module("state_encoder", TokenEncoder(query_in, embedding, dropout));
    } else {
      value_encoder = register_module("value_encoder", TokenEncoder(def.obs_dim + def.act_dim, embedding, dropout));
      query_encoder = register_module("query_encoder", TokenEncoder(query_in, embedding, dropout));
    }
    for (int64_t n = 0; n < def.encoder_layers; ++n)
      value_layers.push_back(register_module("self_attention_" + std::to_string(n), DemoAttention(dot, dropout)));
    memory_norm = register_module("memory_norm", LayerNormE(def.members, def.d_model));
    for (int64_t n = 0; n < def.attention_layers; ++n)
      layers.push_back(register_module("attention_" + std::to_string(n), DemoAttention(dot, dropout)));
    final_norm = register_module("final_norm", LayerNormE(def.members, def.d_model));
    return;
  }
  if (def.trunk == Trunk::kGru) {
    TORCH_CHECK(def.position_prior == 0 && !def.end_flag && def.value_attention_layers == 0,
                "the GRU trunk has no position prior, end flag or value attention");
    query_encoder = register_module("query_encoder", TokenEncoder(query_in, def, dropout));
    for (int64_t e = 0; e < def.members; ++e)
      grus.push_back(register_module("gru_" + std::to_string(e),
                                     torch::nn::GRU(torch::nn::GRUOptions(def.obs_dim + def.act_dim, def.ff)
                                                        .num_layers(def.encoder_layers)
                                                        .batch_first(true))));
    context = register_module("context", LinearE(def.members, def.ff, def.d_model));
    return;
  }
  state_encoder = register_module("state_encoder", TokenEncoder(def.obs_dim, def, dropout));
  value_encoder =
      register_module("value_encoder", TokenEncoder(def.obs_dim + def.act_dim + (def.end_flag ? 1 : 0), def, dropout));
  if (!def.demo_keys) query_encoder = register_module("query_encoder", TokenEncoder(def.obs_dim, def, dropout));
  for (int64_t n = 0; n < def.attention_layers; ++n)
    layers.push_back(register_module("attention_" + std::to_string(n), DemoAttention(def, dropout)));
  NetDef self_attention = def;
  self_attention.tied_distance = false;  // the authors' encoder: scaled dot products among the demo's tokens
  for (int64_t n = 0; n < def.value_attention_layers; ++n)
    value_layers.push_back(
        register_module("value_attention_" + std::to_string(n), DemoAttention(self_attention, dropout)));
  final_norm = register_module("final_norm", LayerNormE(def.members, def.d_model));
}

torch::Tensor DemoTransformerImpl::prepare(const torch::Tensor& obs) const {
  return def.normalize_obs ? (obs - obs_center) * obs_inv_half_range : obs;
}

torch::Tensor DemoTransformerImpl::positions(const torch::Tensor& states) const {
  return states.index_select(-1, position_index);
}

torch::Tensor squared_distances(const torch::Tensor& a, const torch::Tensor& b) {
  return (a.unsqueeze(2) - b.unsqueeze(1)).pow(2).sum(-1);
}

torch::Tensor DemoTransformerImpl::position_bias(const torch::Tensor& obs, const torch::Tensor& demo_positions) const {
  return -def.position_prior * squared_distances(positions(obs), demo_positions);
}

torch::Tensor DemoTransformerImpl::encode_query(const torch::Tensor& obs, const torch::Tensor& goal) {
  torch::Tensor in = prepare(obs);
  if (def.trunk != Trunk::kDemoTransformer) {  // the query is [s, g]
    TORCH_CHECK(goal.defined(), "this trunk's query needs the demo's goal row");
    in = torch::cat({in, goal.unsqueeze(1).expand({obs.size(0), obs.size(1), goal.size(1)})}, -1);
  }
  const torch::Tensor x = for_members(in, def.members);
  if (def.trunk == Trunk::kTransformer) return state_encoder ? state_encoder(x) : query_encoder(x);
  if (def.trunk == Trunk::kGru) return query_encoder(x);
  return def.demo_keys ? state_encoder(x) : query_encoder(x);
}

namespace {

// A memory holding the padding and each demo's goal row [G, obs + act]: [s, a] of its last real step.
DemoMemory goal_memory(const torch::Tensor& states, const torch::Tensor& actions, const torch::Tensor& pad) {
  const int64_t G = states.size(0), L = states.size(1);
  const torch::Tensor rows = torch::cat({states, actions}, -1);
  const torch::Tensor idx = last_real_step(pad, G, L).view({G, 1, 1}).expand({G, 1, rows.size(2)});
  DemoMemory m;
  m.pad = pad;
  m.goal = rows.gather(1, idx).squeeze(1);
  return m;
}

}  // namespace

DemoMemory DemoTransformerImpl::encode_transformer(const torch::Tensor& states, const torch::Tensor& demo_actions,
                                                   const torch::Tensor& pad) {
  const int64_t G = states.size(0), L = states.size(1);
  DemoMemory m = goal_memory(states, demo_actions, pad);
  torch::Tensor x;
  if (def.demo_tokens == DemoTokens::kStateGoal)
    x = state_encoder(
        for_members(torch::cat({states, m.goal.unsqueeze(1).expand({G, L, m.goal.size(1)})}, -1), def.members));
  else
    x = value_encoder(for_members(torch::cat({states, demo_actions}, -1), def.members));
  for (DemoAttention& layer : value_layers) {  // the encoder: every token attends to the real tokens of its demo
    auto [kp, vp] = layer->project(x, x);
    x = layer->forward(x, kp, vp, pad);
  }
  x = memory_norm(x);
  for (DemoAttention& layer : layers) {  // the decoder's keys and values: the encoder's output
    auto [kp, vp] = layer->project(x, x);
    m.keys.push_back(kp);
    m.values.push_back(vp);
  }
  return m;
}

DemoMemory DemoTransformerImpl::encode_gru(const torch::Tensor& states, const torch::Tensor& demo_actions,
                                           const torch::Tensor& pad) {
  const int64_t G = states.size(0), L = states.size(1);
  DemoMemory m = goal_memory(states, demo_actions, pad);
  const torch::Tensor tokens = torch::cat({states, demo_actions}, -1);
  // The GRU is causal and padding only follows the real steps: its output at the last real step is the demo's alone.
  const torch::Tensor idx = last_real_step(pad, G, L).view({G, 1, 1}).expand({G, 1, def.ff});
  std::vector<torch::Tensor> h;
  for (torch::nn::GRU& gru : grus) h.push_back(std::get<0>(gru->forward(tokens)).gather(1, idx).squeeze(1));
  m.context = torch::tanh(context(torch::stack(h)));  // [E, G, d]
  return m;
}

torch::Tensor DemoTransformerImpl::value_tokens(const torch::Tensor& states, const torch::Tensor& demo_actions,
                                                const torch::Tensor& pad) const {
  if (!def.end_flag) return torch::cat({states, demo_actions}, -1);
  const int64_t G = states.size(0), L = states.size(1);
  torch::Tensor flag;
  if (pad.defined()) {  // padding sits at the end of each demo: the last real token is followed by padding or the end
    const torch::Tensor real = pad.logical_not().to(states.dtype());
    const torch::Tensor next_real = torch::cat({real.slice(1, 1), torch::zeros({G, 1}, real.options())}, 1);
    flag = real * (1 - next_real);
  } else {
    flag = torch::zeros({G, L}, states.options());
    flag.select(1, L - 1).fill_(1);
  }
  return torch::cat({states, demo_actions, flag.unsqueeze(-1)}, -1);
}

torch::Tensor DemoTransformerImpl::encode_values(const torch::Tensor& states, const torch::Tensor& demo_actions,
                                                 const torch::Tensor& pad) {
  torch::Tensor values = value_encoder(for_members(value_tokens(states, demo_actions, pad), def.members));
  for (DemoAttention& layer : value_layers) {  // every token queries all real tokens of its own demo
    auto [kp, vp] = layer->project(values, values);
    values = layer->forward(values, kp, vp, pad);
  }
  return values;
}

DemoMemory DemoTransformerImpl::encode_demo(const torch::Tensor& demo_states, const torch::Tensor& demo_actions,
                                            const torch::Tensor& pad) {
  if (def.trunk == Trunk::kTransformer) return encode_transformer(prepare(demo_states), demo_actions, pad);
  if (def.trunk == Trunk::kGru) return encode_gru(prepare(demo_states), demo_actions, pad);
  DemoMemory m;
  m.pad = pad;
  if (def.position_prior > 0) m.positions = positions(demo_states);
  const torch::Tensor states = prepare(demo_states);
  const torch::Tensor values = encode_values(states, demo_actions, pad);
  const torch::Tensor keys =
      def.demo_keys ? state_encoder(for_members(states, def.members)) : values;  // shared with the query
  for (DemoAttention& layer : layers) {
    auto [kp, vp] = layer->project(keys, values);
    m.keys.push_back(kp);
    m.values.push_back(vp);
  }
  return m;
}

torch::Tensor DemoTransformerImpl::forward(const torch::Tensor& obs, const DemoMemory& memory) {
  if (def.trunk == Trunk::kGru) {
    const torch::Tensor q = encode_query(obs, memory.goal);  // [E, G, M, d]
    return torch::cat({q, memory.context.unsqueeze(2).expand(q.sizes())}, -1);
  }
  torch::Tensor c = encode_query(obs, memory.goal);
  const torch::Tensor bias = memory.positions.defined() ? position_bias(obs, memory.positions) : torch::Tensor();
  for (size_t n = 0; n < layers.size(); ++n)
    c = layers[n]->forward(c, memory.keys[n], memory.values[n], memory.pad, bias);
  return final_norm(c);
}

torch::Tensor DemoTransformerImpl::forward_naive(const torch::Tensor& obs, const torch::Tensor& demo_states,
                                                 const torch::Tensor& demo_actions, const torch::Tensor& pad) {
  TORCH_CHECK(def.trunk == Trunk::kDemoTransformer, "the naive attention exists for the demonstration transformer");
  const torch::Tensor states = prepare(demo_states);
  const torch::Tensor values = encode_values(states, demo_actions, pad);
  const torch::Tensor keys = def.demo_keys ? state_encoder(for_members(states, def.members)) : values;
  torch::Tensor c = encode_query(obs);
  const torch::Tensor bias = def.position_prior > 0 ? position_bias(obs, positions(demo_states)) : torch::Tensor();
  for (DemoAttention& layer : layers) c = layer->forward_naive(c, keys, values, pad, bias);
  return final_norm(c);
}

ActorImpl::ActorImpl(const NetDef& d) : def(d) {
  TORCH_CHECK(def.members == 1, "the actor has one member");
  trunk = register_module("trunk", DemoTransformer(def));
  mu = register_module("mu", LinearE(1, def.out_dim(), def.act_dim));
  log_std = register_module("log_std", LinearE(1, def.out_dim(), def.act_dim));
}

std::pair<torch::Tensor, torch::Tensor> ActorImpl::heads(const torch::Tensor& features) {
  return {mu(features).squeeze(0), torch::clamp(log_std(features), -20.0, 2.0).squeeze(0)};
}

PolicySample ActorImpl::sample(const torch::Tensor& obs, const DemoMemory& memory, at::Generator& gen) {
  auto [m, ls] = heads(trunk(obs, memory));
  return squash(m, ls, torch::randn(m.sizes(), gen, m.options()));
}

PolicySample ActorImpl::sample_with_noise(const torch::Tensor& obs, const DemoMemory& memory,
                                          const torch::Tensor& eps) {
  auto [m, ls] = heads(trunk(obs, memory));
  return squash(m, ls, eps);
}

PolicySample ActorImpl::squash(const torch::Tensor& m, const torch::Tensor& ls, const torch::Tensor& eps) {
  const torch::Tensor std = ls.exp();
  const torch::Tensor u = m + std * eps;
  PolicySample s;
  s.action = def.action_scale * torch::tanh(u);
  s.mean_action = def.action_scale * torch::tanh(m);
  // log N(u; mu, std) - log |d a / d u|, with log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)).
  const torch::Tensor log_normal = -0.5 * eps.pow(2) - ls - 0.5 * std::log(2 * M_PI);
  const torch::Tensor log_jac = std::log(def.action_scale) + 2.0 * (std::log(2.0) - u - torch::softplus(-2.0 * u));
  s.log_prob = (log_normal - log_jac).sum(-1);
  return s;
}

torch::Tensor ActorImpl::deterministic(const torch::Tensor& obs, const DemoMemory& memory) {
  return def.action_scale * torch::tanh(heads(trunk(obs, memory)).first);
}

CriticImpl::CriticImpl(const NetDef& d) : def(d) {
  const int64_t E = def.members;
  NetDef trunk_def = def;
  if (def.shared_trunk) trunk_def.members = 1;
  trunk = register_module("trunk", DemoTransformer(trunk_def));
  join = register_module("join", LinearE(E, def.out_dim() + def.act_dim, def.d_model));
  ff1 = register_module("ff1", LinearE(E, def.d_model, def.ff));
  ff2 = register_module("ff2", LinearE(E, def.ff, def.d_model));
  norm = register_module("norm", LayerNormE(E, def.d_model));
  value = register_module("value", LinearE(E, def.d_model, 1));
}

torch::Tensor CriticImpl::forward(const torch::Tensor& obs, const torch::Tensor& action, const DemoMemory& memory) {
  return head(trunk(obs, memory), action);
}

torch::Tensor CriticImpl::head(const torch::Tensor& features, const torch::Tensor& action) {
  std::vector<int64_t> shape = features.sizes().vec();
  shape[0] = def.members;  // a shared trunk's one member feeds every head
  torch::Tensor h = leaky(join(torch::cat({features.expand(shape), for_members(action, def.members)}, -1)));
  const bool t = is_training();
  h = norm(h + trunk->dropout->apply(ff2(trunk->dropout->apply(leaky(ff1(h)), t)), t));
  return value(h).squeeze(-1);
}

void use_one_thread() {
  torch::set_num_threads(1);
  using SetThreads = void (*)(int);
  if (auto f = reinterpret_cast<SetThreads>(::dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) f(1);
}

void retain_freed_memory() {
#ifdef __GLIBC__
  // A fixed mmap threshold at glibc's maximum (32 MiB on 64-bit) puts every tensor of an update on the heap, and a
  // trim threshold above any training's footprint keeps the heap's freed top. Setting either turns off glibc's
  // dynamic thresholds, so both are set.
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

void hard_update(torch::nn::Module& target, const torch::nn::Module& source) {
  torch::NoGradGuard guard;
  auto t = target.parameters(), s = source.parameters();
  for (size_t i = 0; i < t.size(); ++i) t[i].copy_(s[i]);
}

}  // namespace osil::ddt
