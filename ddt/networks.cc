// SPDX-License-Identifier: MIT
#include "ddt/networks.h"

#include <dlfcn.h>

#include <cmath>

namespace osil::ddt {
namespace {

torch::Tensor leaky(const torch::Tensor& x) { return torch::leaky_relu(x, 0.01); }

torch::Tensor masked_softmax(torch::Tensor scores, const torch::Tensor& pad) {
  // scores [..., L]; pad [G, L] broadcast over the middle dimensions.
  if (pad.defined()) {
    std::vector<int64_t> shape(static_cast<size_t>(scores.dim()), 1);
    shape[0] = pad.size(0);
    shape.back() = pad.size(1);
    scores = scores.masked_fill(pad.view(shape), -std::numeric_limits<float>::infinity());
  }
  return torch::softmax(scores, -1);
}

}  // namespace

TokenEncoderImpl::TokenEncoderImpl(int64_t in, const NetDef& def) {
  input = register_module("input", torch::nn::Linear(in, def.d_model));
  for (int64_t k = 1; k < def.encoder_layers; ++k) {
    const std::string n = std::to_string(k);
    ff1.push_back(register_module("ff1_" + n, torch::nn::Linear(def.d_model, def.ff)));
    ff2.push_back(register_module("ff2_" + n, torch::nn::Linear(def.ff, def.d_model)));
    norms.push_back(register_module("norm_" + n, torch::nn::LayerNorm(torch::nn::LayerNormOptions({def.d_model}))));
  }
}

torch::Tensor TokenEncoderImpl::forward(const torch::Tensor& x) {
  torch::Tensor h = leaky(input(x));
  for (size_t k = 0; k < ff1.size(); ++k) h = norms[k](h + ff2[k](leaky(ff1[k](h))));
  return h;
}

DemoAttentionImpl::DemoAttentionImpl(const NetDef& def) : heads(def.heads), d_head(def.d_model / def.heads) {
  TORCH_CHECK(def.d_model % def.heads == 0, "d_model must be a multiple of heads");
  q = register_module("q", torch::nn::Linear(def.d_model, def.d_model));
  k = register_module("k", torch::nn::Linear(def.d_model, def.d_model));
  v = register_module("v", torch::nn::Linear(def.d_model, def.d_model));
  out = register_module("out", torch::nn::Linear(def.d_model, def.d_model));
  ff1 = register_module("ff1", torch::nn::Linear(def.d_model, def.ff));
  ff2 = register_module("ff2", torch::nn::Linear(def.ff, def.d_model));
  norm1 = register_module("norm1", torch::nn::LayerNorm(torch::nn::LayerNormOptions({def.d_model})));
  norm2 = register_module("norm2", torch::nn::LayerNorm(torch::nn::LayerNormOptions({def.d_model})));
}

std::pair<torch::Tensor, torch::Tensor> DemoAttentionImpl::project(const torch::Tensor& keys,
                                                                   const torch::Tensor& values) {
  const int64_t G = keys.size(0), L = keys.size(1);
  return {k(keys).view({G, L, heads, d_head}).transpose(1, 2), v(values).view({G, L, heads, d_head}).transpose(1, 2)};
}

torch::Tensor DemoAttentionImpl::forward(const torch::Tensor& c, const torch::Tensor& kp, const torch::Tensor& vp,
                                         const torch::Tensor& pad) {
  const int64_t G = c.size(0), M = c.size(1);
  const torch::Tensor qp = q(c).view({G, M, heads, d_head}).transpose(1, 2);  // [G, h, M, dh]
  const torch::Tensor w = masked_softmax(torch::matmul(qp, kp.transpose(-1, -2)) / std::sqrt(double(d_head)), pad);
  const torch::Tensor att = torch::matmul(w, vp).transpose(1, 2).reshape({G, M, heads * d_head});
  torch::Tensor h = norm1(c + out(att));
  return norm2(h + ff2(leaky(ff1(h))));
}

torch::Tensor DemoAttentionImpl::forward_naive(const torch::Tensor& c, const torch::Tensor& keys,
                                               const torch::Tensor& values, const torch::Tensor& pad) {
  const int64_t G = c.size(0), M = c.size(1), L = keys.size(1), D = keys.size(2);
  // Tile the demo for every query, then project: [G, M, L, d] (the authors' cost).
  const torch::Tensor kt = keys.unsqueeze(1).expand({G, M, L, D}).contiguous();
  const torch::Tensor vt = values.unsqueeze(1).expand({G, M, L, D}).contiguous();
  const torch::Tensor kp = k(kt).view({G, M, L, heads, d_head}).permute({0, 1, 3, 2, 4});  // [G, M, h, L, dh]
  const torch::Tensor vp = v(vt).view({G, M, L, heads, d_head}).permute({0, 1, 3, 2, 4});
  const torch::Tensor qp = q(c).view({G, M, heads, 1, d_head});                             // [G, M, h, 1, dh]
  const torch::Tensor w =
      masked_softmax(torch::matmul(qp, kp.transpose(-1, -2)) / std::sqrt(double(d_head)), pad);  // [G, M, h, 1, L]
  const torch::Tensor att = torch::matmul(w, vp).reshape({G, M, heads * d_head});
  torch::Tensor h = norm1(c + out(att));
  return norm2(h + ff2(leaky(ff1(h))));
}

DemoTransformerImpl::DemoTransformerImpl(const NetDef& d) : def(d) {
  state_encoder = register_module("state_encoder", TokenEncoder(def.obs_dim, def));
  value_encoder = register_module("value_encoder", TokenEncoder(def.obs_dim + def.act_dim, def));
  if (!def.demo_keys) query_encoder = register_module("query_encoder", TokenEncoder(def.obs_dim, def));
  for (int64_t n = 0; n < def.attention_layers; ++n)
    layers.push_back(register_module("attention_" + std::to_string(n), DemoAttention(def)));
  final_norm = register_module("final_norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({def.d_model})));
}

DemoMemory DemoTransformerImpl::encode_demo(const torch::Tensor& demo_states, const torch::Tensor& demo_actions,
                                            const torch::Tensor& pad) {
  DemoMemory m;
  m.pad = pad;
  const torch::Tensor values = value_encoder(torch::cat({demo_states, demo_actions}, -1));
  const torch::Tensor keys = def.demo_keys ? state_encoder(demo_states) : values;  // shared with the query
  for (DemoAttention& layer : layers) {
    auto [kp, vp] = layer->project(keys, values);
    m.keys.push_back(kp);
    m.values.push_back(vp);
  }
  return m;
}

torch::Tensor DemoTransformerImpl::forward(const torch::Tensor& obs, const DemoMemory& memory) {
  torch::Tensor c = encode_query(obs);
  for (size_t n = 0; n < layers.size(); ++n) c = layers[n]->forward(c, memory.keys[n], memory.values[n], memory.pad);
  return final_norm(c);
}

torch::Tensor DemoTransformerImpl::forward_naive(const torch::Tensor& obs, const torch::Tensor& demo_states,
                                                 const torch::Tensor& demo_actions, const torch::Tensor& pad) {
  const torch::Tensor values = value_encoder(torch::cat({demo_states, demo_actions}, -1));
  const torch::Tensor keys = def.demo_keys ? state_encoder(demo_states) : values;
  torch::Tensor c = encode_query(obs);
  for (DemoAttention& layer : layers) c = layer->forward_naive(c, keys, values, pad);
  return final_norm(c);
}

ActorImpl::ActorImpl(const NetDef& d) : def(d) {
  trunk = register_module("trunk", DemoTransformer(def));
  mu = register_module("mu", torch::nn::Linear(def.d_model, def.act_dim));
  log_std = register_module("log_std", torch::nn::Linear(def.d_model, def.act_dim));
}

std::pair<torch::Tensor, torch::Tensor> ActorImpl::heads(const torch::Tensor& features) {
  return {mu(features), torch::clamp(log_std(features), -20.0, 2.0)};
}

PolicySample ActorImpl::sample(const torch::Tensor& obs, const DemoMemory& memory, at::Generator& gen) {
  auto [m, ls] = heads(trunk(obs, memory));
  const torch::Tensor std = ls.exp();
  const torch::Tensor eps = torch::randn(m.sizes(), gen, m.options());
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
  trunk = register_module("trunk", DemoTransformer(def));
  join = register_module("join", torch::nn::Linear(def.d_model + def.act_dim, def.d_model));
  ff1 = register_module("ff1", torch::nn::Linear(def.d_model, def.ff));
  ff2 = register_module("ff2", torch::nn::Linear(def.ff, def.d_model));
  norm = register_module("norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({def.d_model})));
  value = register_module("value", torch::nn::Linear(def.d_model, 1));
}

torch::Tensor CriticImpl::forward(const torch::Tensor& obs, const torch::Tensor& action, const DemoMemory& memory) {
  return head(trunk(obs, memory), action);
}

torch::Tensor CriticImpl::head(const torch::Tensor& features, const torch::Tensor& action) {
  torch::Tensor h = leaky(join(torch::cat({features, action}, -1)));
  h = norm(h + ff2(leaky(ff1(h))));
  return value(h).squeeze(-1);
}

void use_one_thread() {
  torch::set_num_threads(1);
  using SetThreads = void (*)(int);
  if (auto f = reinterpret_cast<SetThreads>(::dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) f(1);
}

void hard_update(torch::nn::Module& target, const torch::nn::Module& source) {
  torch::NoGradGuard guard;
  auto t = target.parameters(), s = source.parameters();
  for (size_t i = 0; i < t.size(); ++i) t[i].copy_(s[i]);
}

void soft_update(torch::nn::Module& target, const torch::nn::Module& source, double tau) {
  torch::NoGradGuard guard;
  auto t = target.parameters(), s = source.parameters();
  for (size_t i = 0; i < t.size(); ++i) t[i].mul_(1.0 - tau).add_(s[i], tau);
}

}  // namespace osil::ddt
