// SPDX-License-Identifier: MIT
// Checkpoint folders of the kit learners: written whole beside the old one, then swapped in, so that a kill at any
// moment leaves either the old or the new checkpoint, never a mix.
#pragma once

#include <array>
#include <filesystem>
#include <functional>
#include <string>

#include "suites/core/io.h"
#include "suites/core/rng.h"

namespace osil::ddt {

/// Fills a fresh `<dir>.tmp` with `write`, then replaces `dir` by it. `write` writes state.json last: its presence
/// marks a complete checkpoint.
inline void write_checkpoint_dir(const std::string& dir,
                                 const std::function<void(const std::filesystem::path&)>& write) {
  namespace fs = std::filesystem;
  const fs::path tmp = dir + ".tmp", old = dir + ".old";
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  write(tmp);
  fs::remove_all(old);
  if (fs::exists(dir)) fs::rename(dir, old);
  fs::rename(tmp, dir);
  fs::remove_all(old);
}

/// An Rng's state as four hex strings (JSON numbers lose 64-bit precision), and back.
inline json rng_to_json(const Rng& rng) {
  json j = json::array();
  for (uint64_t v : rng.state()) j.push_back(hex64(v));
  return j;
}
inline void rng_from_json(const json& j, Rng& rng) {
  std::array<uint64_t, 4> s;
  for (size_t k = 0; k < 4; ++k) s[k] = std::stoull(j.at(k).get<std::string>(), nullptr, 16);
  rng.set_state(s);
}

}  // namespace osil::ddt
