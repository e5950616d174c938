// SPDX-License-Identifier: MIT
#include "suites/core/rng.h"

#include <gtest/gtest.h>

#include <set>

namespace osil {
namespace {

TEST(Rng, SameSeedSameStream) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const uint64_t x = a.next();
    EXPECT_EQ(x, b.next());
    EXPECT_NE(x, c.next());
  }
}

TEST(Rng, UniformInRangeAndIndexUnbiasedEnough) {
  Rng r(7);
  int counts[5] = {0};
  for (int i = 0; i < 50000; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    ++counts[r.index(5)];
  }
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
}

TEST(Rng, DeriveSeedSeparatesLabelsAndIndices) {
  std::set<uint64_t> seen;
  for (int i = 0; i < 20; ++i) {
    seen.insert(derive_seed(0, "a", i));
    seen.insert(derive_seed(0, "b", i));
    seen.insert(derive_seed(1, "a", i));
  }
  EXPECT_EQ(seen.size(), 60u);
  EXPECT_EQ(derive_seed(5, "x", 1, 2, 3), derive_seed(5, "x", 1, 2, 3));
}

}  // namespace
}  // namespace osil
