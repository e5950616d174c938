// SPDX-License-Identifier: MIT
#include "ddt/imitator.h"

#include <cmath>

#include "ddt/fast_actor.h"
#include "suites/core/rng.h"

namespace osil::ddt {
namespace {

// eval_policy=sample: a noise stream that is a function of (demo, episode index of this imitator) only.
class EpisodeNoise {
 public:
  EpisodeNoise(uint64_t demo_id, size_t act_dim) : demo_id_(demo_id), noise_(act_dim) {}
  void reset() { rng_ = mix64(demo_id_ * 0x9E3779B97F4A7C15ULL + episode_++); }
  const float* draw() {
    for (float& e : noise_) e = standard_normal();
    return noise_.data();
  }

 private:
  double uniform01() {   // (0, 1], 53 bits
    rng_ = mix64(rng_);  // SplitMix64 stream
    return (static_cast<double>(rng_ >> 11) + 1.0) * 0x1.0p-53;
  }
  float standard_normal() {  // Box-Muller, written out so every standard library draws the same numbers
    const double r = std::sqrt(-2.0 * std::log(uniform01())), t = 2.0 * M_PI * uniform01();
    return static_cast<float>(r * std::cos(t));
  }
  uint64_t demo_id_, episode_ = 0, rng_ = 0;
  std::vector<float> noise_;
};

// The demonstration transformer's per-step path on FastActor; the torch path computes the same numbers
// (fast_actor_test.cc).
class FastImitator : public Imitator {
 public:
  FastImitator(Actor actor, const Demo& demo, bool sample)
      : fast_(*actor, demo.states.data(), demo.actions.data(), demo.length),
        sample_(sample),
        noise_(static_cast<uint64_t>(demo.id), static_cast<size_t>(actor->def.act_dim)) {}
  void reset() override { noise_.reset(); }
  void act(const float* obs, float* action) override {
    if (!sample_) return fast_.act(obs, action, &attention_);
    fast_.sample(obs, noise_.draw(), action, &attention_);
  }
  bool attention(std::vector<float>* weights) const override {
    *weights = attention_;
    return true;
  }

 private:
  FastActor fast_;
  bool sample_;
  EpisodeNoise noise_;
  std::vector<float> attention_;
};

// Evaluation mode (no dropout) for the scope of one call; a learning-curve imitator acts with the training actor.
class EvalScope {
 public:
  explicit EvalScope(torch::nn::Module& m) : m_(m), was_training_(m.is_training()) {
    if (was_training_) m_.eval();
  }
  ~EvalScope() {
    if (was_training_) m_.train();
  }

 private:
  torch::nn::Module& m_;
  bool was_training_;
};

DemoMemory encode_for_evaluation(Actor& actor, const Demo& demo) {
  EvalScope eval(*actor);
  return encode_one_demo(*actor->trunk, demo);
}

// Any trunk through LibTorch: the demo's memory once, then one forward of one query per step.
class TorchImitator : public Imitator {
 public:
  TorchImitator(Actor actor, const Demo& demo, bool sample)
      : actor_(std::move(actor)),
        memory_(encode_for_evaluation(actor_, demo)),
        sample_(sample),
        noise_(static_cast<uint64_t>(demo.id), static_cast<size_t>(actor_->def.act_dim)) {}
  void reset() override { noise_.reset(); }
  void act(const float* obs, float* action) override {
    c10::InferenceMode guard;
    EvalScope eval(*actor_);
    const int64_t od = actor_->def.obs_dim, ad = actor_->def.act_dim;
    const torch::Tensor o = torch::from_blob(const_cast<float*>(obs), {1, 1, od});
    torch::Tensor a;
    if (sample_)
      a = actor_->sample_with_noise(o, memory_, torch::from_blob(const_cast<float*>(noise_.draw()), {1, 1, ad})).action;
    else
      a = actor_->deterministic(o, memory_);
    a = a.contiguous();
    std::copy_n(a.data_ptr<float>(), ad, action);
  }

 private:
  Actor actor_;
  DemoMemory memory_;
  bool sample_;
  EpisodeNoise noise_;
};

}  // namespace

DemoMemory encode_one_demo(DemoTransformerImpl& trunk, const Demo& demo) {
  torch::NoGradGuard no_grad;
  const int64_t od = trunk.def.obs_dim, ad = trunk.def.act_dim;
  const auto f = torch::kFloat32;
  const torch::Tensor ds = torch::from_blob(const_cast<float*>(demo.states.data()), {1, demo.length, od}, f).clone();
  const torch::Tensor da = torch::from_blob(const_cast<float*>(demo.actions.data()), {1, demo.length, ad}, f).clone();
  return trunk.encode_demo(ds, da, torch::Tensor());
}

std::unique_ptr<Imitator> make_imitator(const Actor& actor, const Demo& demo, bool sample) {
  if (actor->def.trunk == Trunk::kDemoTransformer) return std::make_unique<FastImitator>(actor, demo, sample);
  return std::make_unique<TorchImitator>(actor, demo, sample);
}

}  // namespace osil::ddt
