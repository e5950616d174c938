// SPDX-License-Identifier: MIT
#include "ddt/fast_actor.h"

#include <gtest/gtest.h>

namespace osil::ddt {
namespace {

// (demonstration transformer?, tied-distance attention scores?)
class FastActorArch : public ::testing::TestWithParam<std::pair<bool, bool>> {};

TEST_P(FastActorArch, EqualsTheTorchActor) {
  NetDef d;
  d.demo_keys = GetParam().first;
  d.tied_distance = GetParam().second;
  d.d_model = 64;
  d.heads = 4;
  d.ff = 96;
  d.encoder_layers = 3;
  d.attention_layers = 3;
  torch::manual_seed(9);
  Actor actor(d);
  const int64_t L = 13;
  const auto ds = torch::randn({L, 10}) * 3, da = torch::randn({L, 2});
  FastActor fast(*actor, ds.data_ptr<float>(), da.data_ptr<float>(), L);
  torch::NoGradGuard guard;
  const DemoMemory mem = actor->trunk->encode_demo(ds.unsqueeze(0), da.unsqueeze(0), {});
  for (int k = 0; k < 20; ++k) {
    const auto obs = torch::randn({10}) * 4;
    float a[2];
    fast.act(obs.data_ptr<float>(), a);
    const auto ref = actor->deterministic(obs.view({1, 1, 10}), mem).flatten();
    EXPECT_NEAR(a[0], ref[0].item<float>(), 1e-5);
    EXPECT_NEAR(a[1], ref[1].item<float>(), 1e-5);
  }
}

INSTANTIATE_TEST_SUITE_P(Ddt, FastActorArch,
                         ::testing::Values(std::pair{true, false}, std::pair{false, false}, std::pair{true, true}));

}  // namespace
}  // namespace osil::ddt
