// SPDX-License-Identifier: MIT
// A tiny learner built as its own shared library and loaded with --plugin: it always moves toward the demo's
// goal in a straight line, clipped to one unit per step. It links nothing of osil-bench; the registry symbols
// come from the executable that loads it.
#include <cmath>

#include "benchmark/learner.h"

namespace {

class StraightImitator : public osil::Imitator {
 public:
  explicit StraightImitator(const osil::Demo& demo) : demo_(demo) {}
  void reset() override { t_ = 0; }
  void act(const float*, float* action) override {
    // Open-loop along the straight line from the demo's start to its goal.
    const double gx = demo_.variant.params[0], gy = demo_.variant.params[1];
    const double dx = gx - demo_.sim_states[0], dy = gy - demo_.sim_states[1];
    const double n = std::max(1.0, std::hypot(dx, dy));
    action[0] = static_cast<float>(dx / n);
    action[1] = static_cast<float>(dy / n);
    ++t_;
  }

 private:
  const osil::Demo& demo_;
  int t_ = 0;
};

class StraightLearner : public osil::Learner {
 public:
  std::unique_ptr<osil::Imitator> imitator(const osil::Demo& demo) const override {
    return std::make_unique<StraightImitator>(demo);
  }
};

}  // namespace

OSIL_DEFINE_PLUGIN {
  registry.add("tiny-straight", "test plugin: walks straight at the goal",
               [] { return std::unique_ptr<osil::Learner>(new StraightLearner()); });
}
