// SPDX-License-Identifier: MIT
#include "ddt/flat_parameters.h"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>

namespace osil::ddt {
namespace {

// Sizes whose element counts are not multiples of the vector width (35, 7, 21, 3), so both the vectorised and the
// scalar tails of LibTorch's kernels are exercised per tensor.
torch::nn::Sequential net() {
  torch::manual_seed(3);
  return torch::nn::Sequential(torch::nn::Linear(5, 7), torch::nn::Tanh(), torch::nn::Linear(7, 3));
}

std::unique_ptr<torch::optim::Optimizer> per_tensor(torch::nn::Sequential& m, const std::string& kind) {
  if (kind == "adam") return std::make_unique<torch::optim::Adam>(m->parameters(), torch::optim::AdamOptions(3e-3));
  return std::make_unique<torch::optim::RMSprop>(m->parameters(), torch::optim::RMSpropOptions(3e-3));
}

void train(torch::nn::Sequential& m, torch::optim::Optimizer& opt, int steps, int first) {
  for (int i = first; i < first + steps; ++i) {
    torch::manual_seed(100 + i);  // the same batch for every module at step i
    const torch::Tensor x = torch::randn({8, 5}), y = torch::randn({8, 3});
    opt.zero_grad();
    (m->forward(x) - y).pow(2).mean().backward();
    opt.step();
  }
}

bool same_bits(torch::nn::Sequential& a, torch::nn::Sequential& b) {
  const auto pa = a->parameters(), pb = b->parameters();
  for (size_t i = 0; i < pa.size(); ++i)
    if (!torch::equal(pa[i], pb[i])) return false;
  return true;
}

std::string saved(const torch::optim::Optimizer& opt) {
  std::ostringstream out;
  torch::save(opt, out);
  return out.str();
}
void load(torch::optim::Optimizer& opt, const std::string& bytes) {
  std::istringstream in(bytes);
  torch::load(opt, in);
}

class FlatOptimizerKind : public ::testing::TestWithParam<std::string> {};

TEST_P(FlatOptimizerKind, StepsToTheSameBitsAsPerTensor) {
  auto a = net(), b = net();
  auto opt_a = per_tensor(a, GetParam());
  FlatParameters flat(b->parameters(), true);
  auto opt_b = make_flat_optimizer(flat, GetParam(), 3e-3, 0);
  train(a, *opt_a, 40, 0);
  train(b, *opt_b, 40, 0);
  EXPECT_TRUE(same_bits(a, b));
  // And it learned something: the weights moved.
  auto c = net();
  EXPECT_FALSE(same_bits(a, c));
}

TEST_P(FlatOptimizerKind, CheckpointsAreInterchangeableWithThePerTensorFormat) {
  auto a = net();
  auto opt_a = per_tensor(a, GetParam());
  train(a, *opt_a, 10, 0);

  // A per-tensor checkpoint resumed flat...
  auto b = net();
  FlatParameters flat(b->parameters(), true);
  auto opt_b = make_flat_optimizer(flat, GetParam(), 3e-3, 0);
  {
    torch::NoGradGuard guard;
    for (size_t i = 0; i < a->parameters().size(); ++i) b->parameters()[i].copy_(a->parameters()[i]);
  }
  load(*opt_b, saved(*opt_a));
  // ...and a flat checkpoint resumed per tensor.
  auto c = net();
  auto opt_c = per_tensor(c, GetParam());
  train(b, *opt_b, 5, 10);
  {
    torch::NoGradGuard guard;
    for (size_t i = 0; i < b->parameters().size(); ++i) c->parameters()[i].copy_(b->parameters()[i]);
  }
  load(*opt_c, saved(*opt_b));

  train(a, *opt_a, 15, 10);
  train(b, *opt_b, 10, 15);
  train(c, *opt_c, 10, 15);
  EXPECT_TRUE(same_bits(a, b));
  EXPECT_TRUE(same_bits(a, c));
}

INSTANTIATE_TEST_SUITE_P(FlatParameters, FlatOptimizerKind, ::testing::Values("adam", "rmsprop"));

TEST(FlatParameters, ALoadWithoutRebindIsCaughtAtTheNextStep) {
  auto a = net(), b = net();
  FlatParameters flat(b->parameters(), true);
  auto opt = make_flat_optimizer(flat, "adam", 3e-3, 0);
  {
    torch::NoGradGuard guard;
    a->parameters()[0].add_(1.0);
  }
  std::stringstream bytes;
  torch::save(a, bytes);
  torch::load(b, bytes);  // gives each parameter its own storage again
  EXPECT_TRUE(same_bits(a, b));
  EXPECT_THROW(train(b, *opt, 1, 0), std::logic_error);
  flat.rebind();
  EXPECT_TRUE(same_bits(a, b));  // the loaded values, now in the buffer
  EXPECT_NO_THROW(train(b, *opt, 1, 0));
  EXPECT_FALSE(same_bits(a, b));
}

TEST(FlatParameters, SoftUpdateEqualsThePerTensorOne) {
  auto target_a = net(), target_b = net();
  torch::manual_seed(9);
  auto source = torch::nn::Sequential(torch::nn::Linear(5, 7), torch::nn::Tanh(), torch::nn::Linear(7, 3));
  {
    torch::NoGradGuard guard;
    const auto t = target_a->parameters(), s = source->parameters();
    for (size_t i = 0; i < t.size(); ++i) t[i].mul_(1.0 - 0.005).add_(s[i], 0.005);
  }
  FlatParameters t(target_b->parameters(), false), s(source->parameters(), true);
  soft_update(t, s, 0.005);
  EXPECT_TRUE(same_bits(target_a, target_b));
}

TEST(FlatParameters, AnUnknownOptimizerIsAnInputError) {
  auto m = net();
  FlatParameters flat(m->parameters(), true);
  EXPECT_THROW(make_flat_optimizer(flat, "sgd", 1e-3, 0), std::runtime_error);
}

}  // namespace
}  // namespace osil::ddt
