// SPDX-License-Identifier: MIT
// One libFuzzer binary per target (tests/fuzz/targets.h): fuzz_<name>, built with OSIL_FUZZ; OSIL_FUZZ_TARGET names
// the target function. Build and run: docs/reliability.md.
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return osil::fuzz::OSIL_FUZZ_TARGET(data, size);
}
