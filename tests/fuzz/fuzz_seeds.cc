// SPDX-License-Identifier: MIT
// Writes a fuzz target's seed corpus (valid files from the project's own writers): fuzz_seeds TARGET DIR.
#include <cstdio>
#include <filesystem>
#include <string>

#include "suites/core/io.h"
#include "tests/fuzz/targets.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: fuzz_seeds TARGET DIR\n");
    return 2;
  }
  const auto seeds = osil::fuzz::seed_inputs(argv[1]);
  if (seeds.empty()) {
    std::fprintf(stderr, "fuzz_seeds: no target '%s'\n", argv[1]);
    return 2;
  }
  for (size_t i = 0; i < seeds.size(); ++i)
    osil::write_file_atomic((std::filesystem::path(argv[2]) / ("seed_" + std::to_string(i))).string(), seeds[i]);
  std::printf("fuzz_seeds: %zu seeds in %s\n", seeds.size(), argv[2]);
  return 0;
}
