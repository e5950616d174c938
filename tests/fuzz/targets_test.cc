// SPDX-License-Identifier: MIT
// A short pass of every fuzz target (tests/fuzz/targets.h): its seed inputs and a few hundred deterministic
// mutations of them (bit flips, boundary bytes, truncations, repeated and deleted spans). A crash or an exception
// other than the readers' clean errors fails the test; the long libFuzzer runs are in docs/reliability.md.
#include "tests/fuzz/targets.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "suites/core/io.h"
#include "suites/core/rng.h"

namespace osil::fuzz {
namespace {

std::string mutate(std::string s, Rng& rng) {
  static const char kBoundary[] = {'\0', '\x7f', '\x80', '\xff', '9', '-', '"', '{', '[', 'e'};
  const int edits = 1 + static_cast<int>(rng.next() % 4);
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const size_t at = rng.next() % s.size();
    switch (rng.next() % 5) {
      case 0:
        s[at] = static_cast<char>(s[at] ^ (1 << (rng.next() % 8)));
        break;
      case 1:
        s[at] = kBoundary[rng.next() % sizeof kBoundary];
        break;
      case 2:
        s.resize(std::max<size_t>(1, at));
        break;
      case 3: {
        const size_t n = std::min<size_t>(s.size() - at, 1 + rng.next() % 64);
        s.insert(at, s.substr(at, n));
        break;
      }
      default:
        s.erase(at, std::min<size_t>(s.size() - at, 1 + rng.next() % 64));
    }
  }
  return s;
}

class FuzzTargets : public ::testing::TestWithParam<NamedTarget> {};

TEST_P(FuzzTargets, SeedsAndMutationsAreReadOrCleanlyRefused) {
  const NamedTarget t = GetParam();
  const std::vector<std::string> seeds = seed_inputs(t.name);
  ASSERT_FALSE(seeds.empty());
  // Fewer mutations where one input costs a training resume or a dataset's worth of JSON.
  const int mutations = std::string(t.name) == "checkpoint" ? 120 : std::string(t.name) == "dataset" ? 200 : 400;
  Rng rng(derive_seed(0, t.name));
  for (int k = -static_cast<int>(seeds.size()); k < mutations; ++k) {
    const std::string input =
        k < 0 ? seeds[static_cast<size_t>(-k - 1)] : mutate(seeds[static_cast<size_t>(k) % seeds.size()], rng);
    try {
      t.run(reinterpret_cast<const uint8_t*>(input.data()), input.size());
    } catch (const std::exception& e) {
      ADD_FAILURE() << t.name << " input " << k << " (" << input.size() << " bytes): " << e.what();
      if (const char* dir = std::getenv("OSIL_FUZZ_FINDINGS"))  // keep the input for a reproduction
        write_file_atomic(std::string(dir) + "/" + t.name + "-" + std::to_string(k), input);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(All, FuzzTargets, ::testing::ValuesIn(all_targets()),
                         [](const ::testing::TestParamInfo<NamedTarget>& info) {
                           return std::string(info.param.name);
                         });

}  // namespace
}  // namespace osil::fuzz
