// SPDX-License-Identifier: MIT
// The fuzz targets: every reader of outside bytes, each a function of one input. libFuzzer drives them
// (tests/fuzz/fuzz_main.cc, built with OSIL_FUZZ), and the tests run a short deterministic pass of each
// (tests/fuzz/targets_test.cc). A target returns normally where the input is read or refused with an InputError
// (or, for the raw bytes, a JSON or CBOR parse error); any other exception, a crash, a leak or undefined behaviour is
// a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace osil::fuzz {

using Target = int (*)(const uint8_t* data, size_t size);

/// A dataset file. Byte 0: bit 0 CBOR (else JSON), bit 1 renew the checksum after parsing, so that the validation
/// behind it is reached by mutated content.
int dataset(const uint8_t* data, size_t size);
/// A run file (what `leaderboard` and `verify --no-datasets` read).
int run_file(const uint8_t* data, size_t size);
/// A plan file (`run --plan`).
int plan_file(const uint8_t* data, size_t size);
/// A setting string with its overrides; byte 0 picks the suite.
int setting(const uint8_t* data, size_t size);
/// Learner options, one key=value per line; byte 0 picks the learner.
int learner_options(const uint8_t* data, size_t size);
/// A file of a DDT training checkpoint or saved model, replaced by the input's bytes, then the folder loaded as a
/// model and resumed from. Byte 0: which file (state.json, actor.pt, critics.pt, buffers.bin, a model's config.json,
/// checksums.json); bit 3 renew the checksums, so that the readers behind them are reached.
int checkpoint(const uint8_t* data, size_t size);

struct NamedTarget {
  const char* name;
  Target run;
};
/// Every target, by the name its fuzzer binary has (fuzz_<name>).
const std::vector<NamedTarget>& all_targets();

/// Seed inputs for a target (valid files written by the project's own writers), for a corpus or the tests' pass.
std::vector<std::string> seed_inputs(const std::string& target);

}  // namespace osil::fuzz
