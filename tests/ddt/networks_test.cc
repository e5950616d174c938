// SPDX-License-Identifier: MIT
#include "ddt/networks.h"

#include <gtest/gtest.h>

namespace osil::ddt {
namespace {

NetDef small() {
  NetDef d;
  d.obs_dim = 10;
  d.act_dim = 2;
  d.d_model = 32;
  d.heads = 4;
  d.ff = 48;
  d.encoder_layers = 3;
  d.attention_layers = 3;
  return d;
}

class Scores : public ::testing::TestWithParam<bool> {};  // tied-distance scores?

// The batching invariants every trunk option keeps: grouped attention equals the naive (per-query) one, demo 1's
// padded tokens (from `length` on) can hold anything, and demo 1 alone equals itself in the padded batch. Returns
// the grouped output.
torch::Tensor expect_batching_invariants(DemoTransformer& trunk, const torch::Tensor& obs, const torch::Tensor& ds,
                                         const torch::Tensor& da, const torch::Tensor& pad, int64_t length) {
  using torch::indexing::Slice;
  const auto grouped = trunk->forward(obs, trunk->encode_demo(ds, da, pad));
  EXPECT_LT((grouped - trunk->forward_naive(obs, ds, da, pad)).abs().max().item<float>(), 1e-5);
  auto ds2 = ds.clone();
  ds2.index_put_({1, Slice(length, ds.size(1))}, 1000.0);
  EXPECT_LT((trunk->forward(obs, trunk->encode_demo(ds2, da, pad)) - grouped).abs().max().item<float>(), 1e-5);
  const auto alone = trunk->forward(obs.slice(0, 1, 2), trunk->encode_demo(ds.slice(0, 1, 2).slice(1, 0, length),
                                                                           da.slice(0, 1, 2).slice(1, 0, length), {}));
  EXPECT_LT((alone - grouped.slice(1, 1, 2)).abs().max().item<float>(), 1e-5);
  return grouped;
}

TEST_P(Scores, GroupedAttentionEqualsNaiveAttention) {
  torch::manual_seed(1);
  NetDef def = small();
  def.tied_distance = GetParam();
  DemoTransformer trunk(def);
  const int64_t G = 3, M = 5, L = 7;
  const auto obs = torch::randn({G, M, 10}), ds = torch::randn({G, L, 10}), da = torch::randn({G, L, 2});
  auto pad = torch::zeros({G, L}, torch::kBool);
  pad.index_put_({1, torch::indexing::Slice(4, L)}, true);  // demo 1 is 4 steps long
  pad.index_put_({2, torch::indexing::Slice(6, L)}, true);
  expect_batching_invariants(trunk, obs, ds, da, pad, 4);
}

INSTANTIATE_TEST_SUITE_P(Networks, Scores, ::testing::Values(false, true));

// The position prior adds -beta |p - p_i|^2 to every logit: grouped and naive attention still agree, padding is
// still ignored, and the prior changes the output (it is wired in).
TEST_P(Scores, PositionPriorKeepsGroupedEqualToNaive) {
  torch::manual_seed(2);
  NetDef def = small();
  def.tied_distance = GetParam();
  def.position_prior = 0.7;
  def.position_dims = {8, 9};
  DemoTransformer trunk(def);
  const int64_t G = 2, M = 4, L = 6;
  const auto obs = torch::randn({G, M, 10}) * 3, ds = torch::randn({G, L, 10}) * 3, da = torch::randn({G, L, 2});
  auto pad = torch::zeros({G, L}, torch::kBool);
  pad.index_put_({1, torch::indexing::Slice(3, L)}, true);
  const auto grouped = expect_batching_invariants(trunk, obs, ds, da, pad, 3);
  NetDef off = def;
  off.position_prior = 0;
  DemoTransformer plain(off);
  torch::NoGradGuard guard;
  for (size_t i = 0; i < plain->parameters().size(); ++i) plain->parameters()[i].copy_(trunk->parameters()[i]);
  EXPECT_GT((plain->forward(obs, plain->encode_demo(ds, da, pad)) - grouped).abs().max().item<float>(), 1e-3);
}

// end_flag marks each demo's last real token in the value encoder's input: the token before the padding, or the
// last; grouped and naive attention still agree, and a demo alone equals itself in the padded batch.
TEST(Networks, EndFlagMarksTheLastRealTokenOfEachDemo) {
  torch::manual_seed(4);
  NetDef def = small();
  def.tied_distance = true;
  def.end_flag = true;
  DemoTransformer trunk(def);
  const int64_t G = 3, M = 4, L = 6;
  const auto obs = torch::randn({G, M, 10}), ds = torch::randn({G, L, 10}), da = torch::randn({G, L, 2});
  auto pad = torch::zeros({G, L}, torch::kBool);
  pad.index_put_({1, torch::indexing::Slice(3, L)}, true);  // demo 1 is 3 steps long
  const auto tokens = trunk->value_tokens(ds, da, pad);
  ASSERT_EQ(tokens.size(-1), 13);
  const auto flags = tokens.select(-1, 12);
  EXPECT_TRUE(
      torch::equal(flags, torch::tensor({{0, 0, 0, 0, 0, 1}, {0, 0, 1, 0, 0, 0}, {0, 0, 0, 0, 0, 1}}, torch::kFloat)));
  EXPECT_TRUE(torch::equal(trunk->value_tokens(ds, da, {}).select(-1, 12).sum(1), torch::ones({G})));
  expect_batching_invariants(trunk, obs, ds, da, pad, 3);
  // The flag is an input the values depend on (it is wired in, not dropped).
  auto unflagged = tokens.clone();
  unflagged.select(-1, 12).zero_();
  torch::NoGradGuard guard;
  EXPECT_GT((trunk->value_encoder(tokens.unsqueeze(0)) - trunk->value_encoder(unflagged.unsqueeze(0)))
                .abs()
                .max()
                .item<float>(),
            1e-4);
}

// Value self-attention (the authors' critic encoder): grouped and naive attention still agree, padding is inert, a
// demo alone equals itself in the padded batch, and a value now depends on the demo's other tokens.
TEST_P(Scores, ValueSelfAttentionKeepsGroupedEqualToNaive) {
  torch::manual_seed(5);
  NetDef def = small();
  def.tied_distance = GetParam();
  def.value_attention_layers = 2;
  def.members = 2;
  DemoTransformer trunk(def);
  ASSERT_EQ(trunk->value_layers.size(), 2u);
  const int64_t G = 3, M = 4, L = 6;
  const auto obs = torch::randn({G, M, 10}), ds = torch::randn({G, L, 10}), da = torch::randn({G, L, 2});
  auto pad = torch::zeros({G, L}, torch::kBool);
  pad.index_put_({1, torch::indexing::Slice(3, L)}, true);  // demo 1 is 3 steps long
  expect_batching_invariants(trunk, obs, ds, da, pad, 3);
  torch::NoGradGuard guard;
  auto moved = ds.clone();
  moved.index_put_({0, L - 1}, moved.index({0, L - 1}) + 1.0);  // only demo 0's last token changes
  const auto before = trunk->encode_values(ds, da, pad), after = trunk->encode_values(moved, da, pad);
  EXPECT_GT((before.select(2, 0) - after.select(2, 0)).abs().max().item<float>(), 1e-4);  // reaches token 0
  NetDef plain = def;
  plain.value_attention_layers = 0;
  DemoTransformer per_token(plain);
  EXPECT_LT((per_token->encode_values(ds, da, pad).select(2, 0) - per_token->encode_values(moved, da, pad).select(2, 0))
                .abs()
                .max()
                .item<float>(),
            1e-6);
}

TEST(Networks, TiedDistanceScoresPickTheNearestKey) {
  // With one projection for query and keys, the first layer's scores are -|W (e(s) - e(s_i))|^2 / sqrt(dh) up to a
  // per-query constant: a query equal to a demo state scores that state highest, at initialisation.
  torch::manual_seed(7);
  NetDef def = small();
  def.tied_distance = true;
  DemoTransformer trunk(def);
  const auto ds = torch::randn({1, 9, 10}) * 2;
  const torch::Tensor keys = trunk->state_encoder(ds.unsqueeze(0));  // [1, 1, L, d]
  auto [kp, vp] = trunk->layers[0]->project(keys, keys);
  for (int i = 0; i < 9; ++i) {
    const torch::Tensor c = trunk->state_encoder(ds.slice(1, i, i + 1).unsqueeze(0));  // [1, 1, 1, d]
    const torch::Tensor qp = trunk->layers[0]->k(c).view({1, 1, 1, def.heads, 8}).transpose(2, 3);
    const torch::Tensor s = trunk->layers[0]->scores(qp, kp).sum(2);  // summed over heads: [1, 1, 1, L]
    EXPECT_EQ(s.flatten().argmax().item<int64_t>(), i);
  }
}

// Copies each member of a two-member critic into a one-member critic (a shared trunk into both), checks the pair's
// outputs equal theirs on random inputs, and returns the pair's Q [2, G, M].
torch::Tensor expect_members_equal_single_critics(Critic& pair) {
  Critic single[2] = {Critic(small()), Critic(small())};
  {
    torch::NoGradGuard g;
    auto from = pair->named_parameters();
    for (int e = 0; e < 2; ++e)
      for (auto& p : single[e]->named_parameters()) {
        const auto& src = from[p.key()];
        const bool shared = pair->def.shared_trunk && p.key().rfind("trunk.", 0) == 0;
        p.value().copy_(shared ? src : src[e].unsqueeze(0));
      }
  }
  const auto obs = torch::randn({2, 4, 10}), act = torch::randn({2, 4, 2}), ds = torch::randn({2, 6, 10}),
             da = torch::randn({2, 6, 2});
  const auto q = pair->forward(obs, act, pair->trunk->encode_demo(ds, da, {}));
  EXPECT_EQ(q.sizes(), (std::vector<int64_t>{2, 2, 4}));
  for (int e = 0; e < 2; ++e) {
    const auto qe = single[e]->forward(obs, act, single[e]->trunk->encode_demo(ds, da, {}));
    EXPECT_LT((q[e] - qe[0]).abs().max().item<float>(), 1e-5) << "member " << e;
  }
  return q;
}

TEST(Networks, EnsembleMembersAreIndependentNetworks) {
  // A two-member critic equals two one-member critics holding the members' weights, on every output.
  torch::manual_seed(6);
  NetDef twin = small();
  twin.members = 2;
  Critic pair(twin);
  const auto q = expect_members_equal_single_critics(pair);
  // Members differ (independent initialisation), and a loss on member 0 leaves member 1's gradients at zero.
  EXPECT_GT((q[0] - q[1]).abs().max().item<float>(), 1e-3);
  q[0].sum().backward();
  for (const auto& p : pair->named_parameters())
    EXPECT_EQ(p.value().grad()[1].abs().sum().item<float>(), 0.0f) << p.key();
}

TEST(Networks, SharedTrunkCriticFeedsEveryHeadFromOneTrunk) {
  // critic_trunk=shared: one trunk (members 1), two heads. Each head equals a separate critic holding the shared
  // trunk and that head's weights; both heads' losses reach the trunk, and the heads stay independent.
  torch::manual_seed(8);
  NetDef twin = small();
  twin.members = 2;
  twin.shared_trunk = true;
  Critic pair(twin);
  for (const auto& p : pair->trunk->named_parameters()) ASSERT_EQ(p.value().size(0), 1) << p.key();
  const auto q = expect_members_equal_single_critics(pair);
  EXPECT_GT((q[0] - q[1]).abs().max().item<float>(), 1e-3);
  q[1].sum().backward();
  for (const auto& p : pair->named_parameters()) {
    ASSERT_TRUE(p.value().grad().defined()) << p.key();
    if (p.key().rfind("trunk.", 0) == 0)
      EXPECT_GT(p.value().grad().abs().sum().item<float>(), 0.0f) << p.key();  // head 1 trains the trunk
    else
      EXPECT_EQ(p.value().grad()[0].abs().sum().item<float>(), 0.0f) << p.key();  // and not head 0
  }
}

TEST_P(Scores, GradientsReachEveryParameter) {
  torch::manual_seed(2);
  NetDef def = small();
  def.tied_distance = GetParam();
  def.dropout = 0.1;  // with masks drawn (below): every parameter still gets a gradient
  Actor actor(def);
  NetDef critic_def = def;
  critic_def.value_attention_layers = 1;  // the critic-only option's layers get gradients too
  Critic critic(critic_def);
  auto gen = at::detail::createCPUGenerator(3);
  actor->trunk->dropout->generator = critic->trunk->dropout->generator = &gen;
  const auto obs = torch::randn({2, 4, 10}), ds = torch::randn({2, 6, 10}), da = torch::randn({2, 6, 2});
  const PolicySample ps = actor->sample(obs, actor->trunk->encode_demo(ds, da, {}), gen);
  const auto q = critic->forward(obs, ps.action, critic->trunk->encode_demo(ds, da, {}));
  (ps.log_prob.mean() - q.mean()).backward();
  for (const auto& p : actor->named_parameters()) {
    ASSERT_TRUE(p.value().grad().defined()) << "actor " << p.key();
    EXPECT_GT(p.value().grad().abs().sum().item<float>(), 0.0f) << "actor " << p.key();
  }
  for (const auto& p : critic->named_parameters()) {
    ASSERT_TRUE(p.value().grad().defined()) << "critic " << p.key();
    EXPECT_GT(p.value().grad().abs().sum().item<float>(), 0.0f) << "critic " << p.key();
  }
}

TEST(Networks, DropoutActsOnlyInTrainingWithTheLearnersGenerator) {
  // dropout=p: active in train mode once a generator is set, and then reproducible from that generator; without a
  // generator or in eval mode the network is the same function as one without dropout (the evaluated policy).
  torch::manual_seed(4);
  NetDef def = small();
  def.tied_distance = true;
  def.dropout = 0.25;
  Critic critic(def);
  const auto obs = torch::randn({2, 4, 10}), ds = torch::randn({2, 6, 10}), da = torch::randn({2, 6, 2});
  const auto act = torch::rand({2, 4, 2}) * 2 - 1;
  torch::NoGradGuard no_grad;
  const auto q = [&] { return critic->forward(obs, act, critic->trunk->encode_demo(ds, da, {})); };
  const torch::Tensor plain = q();  // no generator yet
  auto gen = at::detail::createCPUGenerator(11);
  critic->trunk->dropout->generator = &gen;
  const torch::Tensor first = q(), second = q();
  EXPECT_GT((first - plain).abs().max().item<float>(), 1e-4);   // masks act
  EXPECT_GT((first - second).abs().max().item<float>(), 1e-4);  // fresh masks per forward
  auto again = at::detail::createCPUGenerator(11);
  critic->trunk->dropout->generator = &again;
  EXPECT_TRUE(torch::equal(q(), first));  // the same generator state gives the same masks
  critic->eval();
  EXPECT_TRUE(torch::equal(q(), plain));  // eval mode: no dropout
  critic->train();
  critic->trunk->dropout->p = 0;
  EXPECT_TRUE(torch::equal(q(), plain));  // p = 0: no dropout, no draw
  // The masks drop a share p and scale the rest by 1 / (1 - p), so the expectation is kept.
  const DropoutSource d{0.1, &gen};
  const torch::Tensor y = d.apply(torch::ones({100003}), true);
  const double dropped = (y == 0).to(torch::kDouble).mean().item<double>();
  EXPECT_NEAR(dropped, 0.1, 0.005);
  EXPECT_NEAR(y.max().item<float>(), 1.0f / 0.9f, 1e-4);
  EXPECT_NEAR(y.mean().item<float>(), 1.0f, 0.01);
}

TEST(Networks, TanhGaussianLogProbMatchesChangeOfVariables) {
  // For one dimension: log pi(a) = log N(u) - log(scale (1 - tanh^2 u)); check against a direct evaluation.
  NetDef d = small();
  d.act_dim = 1;
  torch::manual_seed(4);
  Actor actor(d);
  auto gen = at::detail::createCPUGenerator(5);
  const auto obs = torch::randn({1, 3, 10}), ds = torch::randn({1, 4, 10}), da = torch::randn({1, 4, 1});
  const DemoMemory mem = actor->trunk->encode_demo(ds, da, {});
  const PolicySample ps = actor->sample(obs, mem, gen);
  auto [mu, log_std] = actor->heads(actor->trunk->forward(obs, mem));
  const auto u = torch::atanh(ps.action / d.action_scale);
  const auto sd = log_std.exp();
  const auto direct = (-0.5 * ((u - mu) / sd).pow(2) - log_std - 0.5 * std::log(2 * M_PI) -
                       torch::log(d.action_scale * (1 - torch::tanh(u).pow(2))))
                          .sum(-1);
  EXPECT_LT((direct - ps.log_prob).abs().max().item<float>(), 1e-3);
}

// The baselines' trunks. A demo alone and the same demo inside a padded batch give the same features, whatever the
// padding holds; the goal row and the GRU context are read at the last real step.
struct TrunkCase {
  const char* name;
  Trunk trunk;
  DemoTokens tokens;
  int64_t members;
};

class BaselineTrunks : public ::testing::TestWithParam<TrunkCase> {};

TEST_P(BaselineTrunks, ADemoAloneEqualsItselfInAPaddedBatch) {
  using torch::indexing::Slice;
  torch::manual_seed(11);
  NetDef def = small();
  def.trunk = GetParam().trunk;
  def.demo_tokens = GetParam().tokens;
  def.members = GetParam().members;
  DemoTransformer trunk(def);
  const int64_t G = 3, M = 5, L = 7, length = 4;
  const auto obs = torch::randn({G, M, 10}), ds = torch::randn({G, L, 10}), da = torch::randn({G, L, 2});
  auto pad = torch::zeros({G, L}, torch::kBool);
  pad.index_put_({1, Slice(length, L)}, true);
  const auto grouped = trunk->forward(obs, trunk->encode_demo(ds, da, pad));
  ASSERT_EQ(grouped.sizes(), (std::vector<int64_t>{def.members, G, M, def.out_dim()}));
  auto ds2 = ds.clone(), da2 = da.clone();
  ds2.index_put_({1, Slice(length, L)}, 1000.0);
  da2.index_put_({1, Slice(length, L)}, -1000.0);
  EXPECT_LT((trunk->forward(obs, trunk->encode_demo(ds2, da2, pad)) - grouped).abs().max().item<float>(), 1e-5);
  const auto alone = trunk->forward(obs.slice(0, 1, 2), trunk->encode_demo(ds.slice(0, 1, 2).slice(1, 0, length),
                                                                           da.slice(0, 1, 2).slice(1, 0, length), {}));
  EXPECT_LT((alone - grouped.slice(1, 1, 2)).abs().max().item<float>(), 1e-5);
  // The last real step is read: changing it changes demo 1's features, and only demo 1's.
  auto ds3 = ds.clone();
  ds3.index_put_({1, length - 1}, ds3.index({1, length - 1}) + 1.0);
  const auto moved = trunk->forward(obs, trunk->encode_demo(ds3, da, pad));
  EXPECT_GT((moved - grouped).slice(1, 1, 2).abs().max().item<float>(), 1e-4);
  EXPECT_LT((moved - grouped).slice(1, 0, 1).abs().max().item<float>(), 1e-6);
  // Gradients reach every parameter (nothing registered is dead weight).
  trunk->forward(obs, trunk->encode_demo(ds, da, pad)).sum().backward();
  for (const auto& p : trunk->named_parameters())
    EXPECT_TRUE(p.value().grad().defined() && p.value().grad().abs().sum().item<float>() > 0) << p.key();
}

INSTANTIATE_TEST_SUITE_P(
    Networks, BaselineTrunks,
    ::testing::Values(TrunkCase{"transformer_state_goal", Trunk::kTransformer, DemoTokens::kStateGoal, 1},
                      TrunkCase{"transformer_state_action", Trunk::kTransformer, DemoTokens::kStateAction, 2},
                      TrunkCase{"gru", Trunk::kGru, DemoTokens::kStateGoal, 1},
                      TrunkCase{"gru_twins", Trunk::kGru, DemoTokens::kStateGoal, 2}),
    [](const ::testing::TestParamInfo<TrunkCase>& i) { return std::string(i.param.name); });

// The goal row is [s, a] of the last real step: with state-goal tokens, moving only the last step's action changes
// the features (an action enters no other token).
TEST(Networks, TransformerGoalRowIsTheLastRealStep) {
  using torch::indexing::Slice;
  torch::manual_seed(12);
  NetDef def = small();
  def.trunk = Trunk::kTransformer;
  DemoTransformer trunk(def);
  const auto obs = torch::randn({2, 3, 10}), ds = torch::randn({2, 6, 10}), da = torch::randn({2, 6, 2});
  auto pad = torch::zeros({2, 6}, torch::kBool);
  pad.index_put_({0, Slice(3, 6)}, true);
  const auto base = trunk->forward(obs, trunk->encode_demo(ds, da, pad));
  auto da_first = da.clone();
  da_first.index_put_({0, 1}, 5.0);  // not the last real step: no token carries it
  EXPECT_LT((trunk->forward(obs, trunk->encode_demo(ds, da_first, pad)) - base).abs().max().item<float>(), 1e-6);
  auto da_last = da.clone();
  da_last.index_put_({0, 2}, 5.0);
  EXPECT_GT((trunk->forward(obs, trunk->encode_demo(ds, da_last, pad)) - base).abs().max().item<float>(), 1e-4);
  EXPECT_TRUE(last_real_step(pad, 2, 6).equal(torch::tensor({2, 5}, torch::kLong)));
}

}  // namespace
}  // namespace osil::ddt
