// SPDX-License-Identifier: MIT
#include "ddt/fast_actor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <ostream>

namespace osil::ddt {
namespace {

struct Arch {
  bool demo_keys, tied_distance, normalize_obs;
  double position_prior = 0;
  bool end_flag = false;
};
// Named in test listings by its fields (gtest would otherwise print the struct's bytes, padding included).
void PrintTo(const Arch& a, std::ostream* os) {
  *os << (a.demo_keys ? "demo-keys" : "standard") << (a.tied_distance ? " tied" : " dot")
      << (a.normalize_obs ? " box" : "") << " prior " << a.position_prior << (a.end_flag ? " end-flag" : "");
}
class FastActorArch : public ::testing::TestWithParam<Arch> {};

TEST_P(FastActorArch, EqualsTheTorchActor) {
  NetDef d;
  d.demo_keys = GetParam().demo_keys;
  d.tied_distance = GetParam().tied_distance;
  d.normalize_obs = GetParam().normalize_obs;
  d.position_prior = GetParam().position_prior;
  if (d.position_prior > 0) d.position_dims = {8, 9};
  d.end_flag = GetParam().end_flag;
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
    // a policy sample with the same noise (the eval_policy=sample path)
    const auto eps = torch::randn({2});
    fast.sample(obs.data_ptr<float>(), eps.data_ptr<float>(), a);
    const auto sampled = actor->sample_with_noise(obs.view({1, 1, 10}), mem, eps.view({1, 1, 2})).action.flatten();
    EXPECT_NEAR(a[0], sampled[0].item<float>(), 1e-5);
    EXPECT_NEAR(a[1], sampled[1].item<float>(), 1e-5);
    EXPECT_GT(std::abs(a[0] - ref[0].item<float>()) + std::abs(a[1] - ref[1].item<float>()), 1e-4);
  }
}

INSTANTIATE_TEST_SUITE_P(Ddt, FastActorArch,
                         ::testing::Values(Arch{true, false, false}, Arch{false, false, false}, Arch{true, true, false},
                                           Arch{true, true, true}, Arch{false, false, true},
                                           Arch{true, true, false, 0.5}, Arch{true, false, true, 2.0},
                                           Arch{true, true, false, 1.0, true}));

// A strong position prior puts the attention on the demo step nearest to the agent's position, whatever the weights.
TEST(FastActor, StrongPositionPriorAttendsToTheNearestDemoPosition) {
  NetDef d;
  d.d_model = 32;
  d.heads = 4;
  d.ff = 48;
  d.encoder_layers = 2;
  d.attention_layers = 2;
  d.tied_distance = true;
  d.position_prior = 50;
  d.position_dims = {8, 9};
  torch::manual_seed(4);
  Actor actor(d);
  const int64_t L = 9;
  auto ds = torch::randn({L, 10});
  for (int64_t t = 0; t < L; ++t) ds[t][8] = static_cast<float>(t), ds[t][9] = 0.0f;  // a straight demo, 1 unit a step
  const auto da = torch::randn({L, 2});
  FastActor fast(*actor, ds.data_ptr<float>(), da.data_ptr<float>(), L);
  for (const int64_t target : {0, 3, 8}) {
    auto obs = torch::randn({10}) * 4;  // rays unlike any demo state's
    obs[8] = static_cast<float>(target) + 0.2f;
    obs[9] = -0.3f;
    float a[2];
    std::vector<float> attention;
    fast.act(obs.data_ptr<float>(), a, &attention);
    const auto peak = std::max_element(attention.begin(), attention.end()) - attention.begin();
    EXPECT_EQ(peak, target);
    EXPECT_GT(attention[static_cast<size_t>(target)], 0.9f);
  }
}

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
