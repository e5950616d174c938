// SPDX-License-Identifier: MIT
// match: at every step, the action of the demonstration state nearest (L2) to the current observation. The
// match-based OSIL baseline of the paper's Table 15 (Johns, 2021; Valassakis et al., 2022). The observation is the
// setting's: rays and coordinates when coordinates are given, rays only otherwise. Ties go to the earliest step.
#include <limits>

#include "benchmark/learner.h"

namespace osil::baselines {
namespace {

class MatchImitator : public Imitator {
 public:
  MatchImitator(const Demo& demo, size_t obs_dim, size_t act_dim) : demo_(demo), obs_dim_(obs_dim), act_dim_(act_dim) {}
  void act(const float* obs, float* action) override {
    int best = 0;
    float best_d2 = std::numeric_limits<float>::infinity();
    for (int t = 0; t < demo_.length; ++t) {
      const float* s = demo_.state(t, obs_dim_);
      float d2 = 0.0f;
      for (size_t k = 0; k < obs_dim_; ++k) d2 += (s[k] - obs[k]) * (s[k] - obs[k]);
      if (d2 < best_d2) best_d2 = d2, best = t;
    }
    const float* a = demo_.action(best, act_dim_);
    std::copy(a, a + act_dim_, action);
  }

 private:
  const Demo& demo_;
  size_t obs_dim_, act_dim_;
};

class MatchLearner : public Learner {
 public:
  json config() const override { return {{"distance", "L2 over the full observation"}, {"ties", "earliest step"}}; }
  std::unique_ptr<Imitator> imitator(const Demo& demo) const override {
    return std::make_unique<MatchImitator>(demo, spaces_.observation.dim(), spaces_.action.dim());
  }
};

OSIL_REGISTER_LEARNER(MatchLearner, "match",
                      "action of the nearest (L2) demo state to the observation (parameter-free)");

}  // namespace
}  // namespace osil::baselines
