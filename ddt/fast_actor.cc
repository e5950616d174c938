// SPDX-License-Identifier: MIT
#include "ddt/fast_actor.h"

#include <algorithm>
#include <cmath>

namespace osil::ddt {
namespace {

Eigen::VectorXf leaky(Eigen::VectorXf x) {
  for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = x[i] > 0 ? x[i] : 0.01f * x[i];
  return x;
}

}  // namespace

Eigen::VectorXf FastActor::Norm::operator()(const Vec& x) const {
  const float mean = x.mean();
  const Vec c = x.array() - mean;
  const float var = c.squaredNorm() / static_cast<float>(x.size());
  return (c / std::sqrt(var + 1e-5f)).cwiseProduct(g) + b;
}

Eigen::VectorXf FastActor::Encoder::operator()(const Vec& x) const {
  Vec h = leaky(input(x));
  for (size_t k = 0; k < ff1.size(); ++k) h = norms[k](h + ff2[k](leaky(ff1[k](h))));
  return h;
}

FastActor::Linear FastActor::copy(LinearE& l) {
  const torch::Tensor w = l->weight[0].detach().contiguous(), b = l->bias[0].detach().contiguous();
  Linear out;
  out.w = Eigen::Map<const Mat>(w.data_ptr<float>(), w.size(0), w.size(1));
  out.b = Eigen::Map<const Vec>(b.data_ptr<float>(), b.size(0));
  return out;
}

FastActor::Norm FastActor::copy(LayerNormE& n) {
  const torch::Tensor g = n->weight[0].detach().contiguous(), b = n->bias[0].detach().contiguous();
  return {Eigen::Map<const Vec>(g.data_ptr<float>(), g.size(0)), Eigen::Map<const Vec>(b.data_ptr<float>(), b.size(0))};
}

FastActor::Encoder FastActor::copy(TokenEncoderImpl& e) {
  Encoder out;
  out.input = copy(e.input);
  for (size_t k = 0; k < e.ff1.size(); ++k) {
    out.ff1.push_back(copy(e.ff1[k]));
    out.ff2.push_back(copy(e.ff2[k]));
    out.norms.push_back(copy(e.norms[k]));
  }
  return out;
}

FastActor::FastActor(ActorImpl& actor, const float* demo_states, const float* demo_actions, int64_t length)
    : def_(actor.def) {
  TORCH_CHECK(def_.value_attention_layers == 0, "FastActor: value self-attention is a critic-only option");
  DemoTransformerImpl& trunk = *actor.trunk;
  const Encoder key_encoder = copy(*trunk.state_encoder);
  state_encoder_ = def_.demo_keys ? key_encoder : copy(*trunk.query_encoder);  // encodes the query
  const Encoder value_encoder = copy(*trunk.value_encoder);
  const int64_t od = def_.obs_dim, ad = def_.act_dim, d = def_.d_model;
  if (def_.normalize_obs) {
    const torch::Tensor center = trunk.obs_center.contiguous(), inv = trunk.obs_inv_half_range.contiguous();
    obs_center_ = Eigen::Map<const Vec>(center.data_ptr<float>(), od);
    obs_inv_half_range_ = Eigen::Map<const Vec>(inv.data_ptr<float>(), od);
  }
  if (def_.position_prior > 0) {
    demo_positions_.resize(length, static_cast<Eigen::Index>(def_.position_dims.size()));
    for (int64_t t = 0; t < length; ++t)
      for (size_t j = 0; j < def_.position_dims.size(); ++j)
        demo_positions_(t, static_cast<Eigen::Index>(j)) = demo_states[t * od + def_.position_dims[j]];
  }
  Mat keys(length, d), values(length, d);
  Vec sa(od + ad + (def_.end_flag ? 1 : 0));
  for (int64_t t = 0; t < length; ++t) {
    const Vec s = prepare(demo_states + t * od);
    sa.head(od) = s;
    sa.segment(od, ad) = Eigen::Map<const Vec>(demo_actions + t * ad, ad);
    if (def_.end_flag) sa(od + ad) = t == length - 1 ? 1.0f : 0.0f;  // as DemoTransformerImpl::value_tokens
    values.row(t) = value_encoder(sa).transpose();
    if (def_.demo_keys) {
      keys.row(t) = key_encoder(s).transpose();
    } else {
      keys.row(t) = values.row(t);
    }
  }
  for (DemoAttention& l : trunk.layers) {
    Layer layer;
    layer.q = def_.tied_distance ? copy(l->k) : copy(l->q);
    layer.out = copy(l->out);
    layer.ff1 = copy(l->ff1);
    layer.ff2 = copy(l->ff2);
    layer.norm1 = copy(l->norm1);
    layer.norm2 = copy(l->norm2);
    const Linear k = copy(l->k), v = copy(l->v);
    layer.keys = (keys * k.w.transpose()).rowwise() + k.b.transpose();
    layer.values = (values * v.w.transpose()).rowwise() + v.b.transpose();
    const int64_t dh = d / def_.heads;
    layer.key_sq.resize(length, def_.heads);
    for (int64_t h = 0; h < def_.heads; ++h)
      layer.key_sq.col(h) = layer.keys.middleCols(h * dh, dh).rowwise().squaredNorm();
    layers_.push_back(std::move(layer));
  }
  final_norm_ = copy(trunk.final_norm);
  mu_ = copy(actor.mu);
  log_std_ = copy(actor.log_std);
}

FastActor::Vec FastActor::prepare(const float* obs) const {
  const Eigen::Map<const Vec> x(obs, def_.obs_dim);
  if (obs_center_.size() == 0) return x;
  return (x - obs_center_).cwiseProduct(obs_inv_half_range_);
}

FastActor::Vec FastActor::features(const float* obs, std::vector<float>* attention) const {
  const int64_t heads = def_.heads, dh = def_.d_model / def_.heads;
  const float scale = 1.0f / std::sqrt(static_cast<float>(dh));
  Vec c = state_encoder_(prepare(obs));
  Vec att(def_.d_model);
  Vec bias;  // the position prior's logits, the same for every layer and head
  if (demo_positions_.size() > 0) {
    Eigen::RowVectorXf p(demo_positions_.cols());
    for (Eigen::Index j = 0; j < p.size(); ++j) p[j] = obs[def_.position_dims[static_cast<size_t>(j)]];
    bias = -static_cast<float>(def_.position_prior) * (demo_positions_.rowwise() - p).rowwise().squaredNorm();
  }
  for (size_t li = 0; li < layers_.size(); ++li) {
    const Layer& l = layers_[li];
    const Vec q = l.q(c);
    const bool record = attention && li + 1 == layers_.size();
    if (record) attention->assign(static_cast<size_t>(l.keys.rows()), 0.0f);
    for (int64_t h = 0; h < heads; ++h) {
      // scores over the demo for this head, softmax, weighted values
      Vec s = l.keys.middleCols(h * dh, dh) * q.segment(h * dh, dh);
      if (def_.tied_distance) s = 2.0f * s - l.key_sq.col(h);  // -|q - k|^2 up to a per-query constant
      s *= scale;
      if (bias.size() > 0) s += bias;
      s = (s.array() - s.maxCoeff()).exp();
      s /= s.sum();
      att.segment(h * dh, dh) = l.values.middleCols(h * dh, dh).transpose() * s;
      if (record)
        for (Eigen::Index t = 0; t < s.size(); ++t) (*attention)[static_cast<size_t>(t)] += s[t] / heads;
    }
    Vec x = l.norm1(c + l.out(att));
    c = l.norm2(x + l.ff2(leaky(l.ff1(x))));
  }
  return final_norm_(c);
}

void FastActor::act(const float* obs, float* action, std::vector<float>* attention) const {
  const Vec mu = mu_(features(obs, attention));
  for (int64_t k = 0; k < def_.act_dim; ++k) action[k] = static_cast<float>(def_.action_scale) * std::tanh(mu[k]);
}

void FastActor::sample(const float* obs, const float* noise, float* action, std::vector<float>* attention) const {
  const Vec f = features(obs, attention);
  const Vec mu = mu_(f), log_std = log_std_(f);
  for (int64_t k = 0; k < def_.act_dim; ++k) {
    const float std_k = std::exp(std::min(2.0f, std::max(-20.0f, log_std[k])));  // ActorImpl::heads' clamp
    action[k] = static_cast<float>(def_.action_scale) * std::tanh(mu[k] + std_k * noise[k]);
  }
}

}  // namespace osil::ddt
