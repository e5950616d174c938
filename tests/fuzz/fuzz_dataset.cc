// SPDX-License-Identifier: MIT
// libFuzzer target: a dataset file's bytes, read as JSON or CBOR (the first byte chooses), then validated as a
// dataset. Every rejection must be an InputError or a JSON parse error; anything else (a crash, another exception,
// an allocation the file's sizes ask for before they are checked) is a finding. Build and run: docs/reliability.md.
#include <cstddef>
#include <cstdint>

#include "suites/core/demo.h"
#include "suites/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  osil::json j;
  try {
    j = data[0] & 1 ? osil::json::from_cbor(data + 1, data + size) : osil::json::parse(data + 1, data + size);
  } catch (const osil::json::exception&) {
    return 0;  // not JSON / CBOR: the reader's own clean error
  }
  try {
    osil::dataset_from_json(j, "fuzz");
  } catch (const osil::InputError&) {
  }
  return 0;
}
