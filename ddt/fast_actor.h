// SPDX-License-Identifier: MIT
// The actor's per-step path without LibTorch's dispatcher: at one query per step, a torch forward is ~110 small
// ops of ~4 us overhead each; the same math on Eigen matrices copied from the trained weights runs in a fraction
// of that. Keys and values of the demo are projected once per imitator (per episode or demo), as in the torch
// path. tests/ddt/fast_actor_test.cc checks it against ActorImpl::deterministic to 1e-5.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "ddt/networks.h"

namespace osil::ddt {

class FastActor {
 public:
  /// Copies the weights of a trained actor and projects the demo's keys and values (demo: T x obs, T x act).
  FastActor(ActorImpl& actor, const float* demo_states, const float* demo_actions, int64_t length);
  /// The deterministic action scale * tanh(mu) for one observation.
  /// `attention`, when given, receives the last layer's attention over the demo steps, averaged over heads.
  void act(const float* obs, float* action, std::vector<float>* attention = nullptr) const;
  /// A policy sample scale * tanh(mu + exp(log_std) * noise) for one observation, noise: act_dim standard normal
  /// draws (the same squashing as ActorImpl::sample).
  void sample(const float* obs, const float* noise, float* action, std::vector<float>* attention = nullptr) const;

 private:
  using Mat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using Vec = Eigen::VectorXf;
  struct Linear {
    Mat w;  // out x in
    Vec b;
    Vec operator()(const Vec& x) const { return w * x + b; }
  };
  struct Norm {
    Vec g, b;
    Vec operator()(const Vec& x) const;
  };
  struct Encoder {
    Linear input;
    std::vector<Linear> ff1, ff2;
    std::vector<Norm> norms;
    Vec operator()(const Vec& x) const;
  };
  struct Layer {
    Linear q, out, ff1, ff2;
    Norm norm1, norm2;
    Mat keys, values;  // L x d, this layer's projections
    Mat key_sq;        // L x heads: |k|^2 per head (tied-distance scores)
  };
  static Linear copy(LinearE& l);  // member 0 (the actor has one)
  static Norm copy(LayerNormE& n);
  static Encoder copy(TokenEncoderImpl& e);

  NetDef def_;
  Vec obs_center_, obs_inv_half_range_;  ///< The trunk's observation normalisation (empty: raw observations).
  Mat demo_positions_;                   ///< [L, P] raw demo positions when the position prior is on.
  Vec prepare(const float* obs) const;
  Vec features(const float* obs, std::vector<float>* attention) const;  ///< The trunk's output (before the heads).
  Encoder state_encoder_;
  std::vector<Layer> layers_;
  Norm final_norm_;
  Linear mu_, log_std_;
};

}  // namespace osil::ddt
