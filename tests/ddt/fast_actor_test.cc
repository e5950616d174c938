// SPDX-License-Identifier: MIT
#include "ddt/fast_actor.h"

#include <gtest/gtest.h>

#include <cmath>

namespace osil::ddt {
namespace {

struct Arch {
  bool demo_keys, tied_distance, normalize_obs;
};
class FastActorArch : public ::testing::TestWithParam<Arch> {};

TEST_P(FastActorArch, EqualsTheTorchActor) {
  NetDef d;
  d.demo_keys = GetParam().demo_keys;
  d.tied_distance = GetParam().tied_distance;
  d.normalize_obs = GetParam().normalize_obs;
  for (int i = 0; i < 10; ++i) {  // a box of mixed scales, one dimension unbounded (left raw)
    d.obs_low.push_back(i == 3 ? -INFINITY : -1.0f - 2.0f * i);
    d.obs_high.push_back(i == 3 ? INFINITY : 3.0f * i + 0.5f);
  }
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
                         ::testing::Values(Arch{true, false, false}, Arch{false, false, false}, Arch{true, true, false},
                                           Arch{true, true, true}, Arch{false, false, true}));

// The box maps to [-1, 1] per dimension before every encoder; an unbounded dimension passes raw.
TEST(DemoTransformer, NormalisedObservationsSpanMinusOneToOne) {
  NetDef d;
  d.obs_dim = 3;
  d.normalize_obs = true;
  d.obs_low = {0.0f, -12.0f, -INFINITY};
  d.obs_high = {5.0f, 12.0f, INFINITY};
  DemoTransformer t(d);
  const auto x = t->prepare(torch::tensor({{0.0f, -12.0f, 7.0f}, {5.0f, 12.0f, -7.0f}, {2.5f, 3.0f, 0.0f}}));
  EXPECT_TRUE(torch::allclose(x, torch::tensor({{-1.0f, -1.0f, 7.0f}, {1.0f, 1.0f, -7.0f}, {0.0f, 0.25f, 0.0f}}))) << x;
  d.normalize_obs = false;
  EXPECT_EQ(DemoTransformer(d)->named_buffers().size(), 0u);  // raw models keep their saved layout
}

}  // namespace
}  // namespace osil::ddt
