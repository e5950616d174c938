// SPDX-License-Identifier: MIT
// replay: plays the demonstration's actions open-loop, then stands still. The replay-based OSIL baseline of the
// paper's Table 15 (Wen et al., 2022 replays demonstrations once the task is identified).
#include <algorithm>

#include "benchmark/learner.h"

namespace osil::baselines {
namespace {

class ReplayImitator : public Imitator {
 public:
  ReplayImitator(const Demo& demo, size_t act_dim) : demo_(demo), act_dim_(act_dim) {}
  void reset() override { t_ = 0; }
  void act(const float*, float* action) override {
    if (t_ < demo_.length) {
      const float* a = demo_.action(t_, act_dim_);
      std::copy(a, a + act_dim_, action);
    } else {
      std::fill(action, action + act_dim_, 0.0f);
    }
    ++t_;
  }

 private:
  const Demo& demo_;
  size_t act_dim_;
  int t_ = 0;
};

class ReplayLearner : public Learner {
 public:
  json config() const override { return {{"after_demo", "zero action"}}; }
  std::unique_ptr<Imitator> imitator(const Demo& demo) const override {
    return std::make_unique<ReplayImitator>(demo, spaces_.action.dim());
  }
};

OSIL_REGISTER_LEARNER(ReplayLearner, "replay", "plays the demo's actions open-loop (parameter-free)");

}  // namespace
}  // namespace osil::baselines
