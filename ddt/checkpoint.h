// SPDX-License-Identifier: MIT
// Checkpoint folders of the kit learners: written whole beside the old one, then swapped in, so that a kill at any
// moment leaves either the old or the new checkpoint, never a mix. state.json, written last, holds each file's
// checksum and its own, so that a truncated or bit-flipped checkpoint is recognised before anything is read from it.
#pragma once

#include <array>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "suites/core/error.h"
#include "suites/core/io.h"
#include "suites/core/rng.h"

namespace osil::ddt {

/// A checkpoint whose bytes are not those written (truncated, bit-flipped, a file missing). Resuming treats it as
/// absent (checkpoint_to_resume); reading it as a model is an error.
class CorruptCheckpoint : public InputError {
 public:
  using InputError::InputError;
};

/// The checksum of one file's bytes (FNV-1a 64, hex).
inline std::string file_checksum(const std::filesystem::path& p) { return hex64(fnv1a64(read_file(p.string()))); }

/// Records the checksum of `state` (without its "checksum" field) in it: what read_checkpoint_state checks.
inline void seal_checkpoint_state(json& state) {
  state.erase("checksum");
  state["checksum"] = hex64(fnv1a64(state.dump()));
}

/// Fills a fresh `<dir>.tmp` with `write`, which writes every file but state.json and returns the state; records
/// each file's checksum and the state's own in it, writes state.json last (its presence marks a complete
/// checkpoint), then replaces `dir` by the new folder. A failed write (a full disk) leaves `dir` as it was and no
/// temporary folder, and throws InputError naming the checkpoint.
inline void write_checkpoint_dir(const std::string& dir,
                                 const std::function<json(const std::filesystem::path&)>& write) {
  namespace fs = std::filesystem;
  const fs::path tmp = dir + ".tmp", old = dir + ".old";
  try {
    fs::remove_all(tmp);
    fs::create_directories(tmp);
    json state = write(tmp);
    json files = json::object();
    for (const auto& e : fs::directory_iterator(tmp))
      if (e.is_regular_file() && e.path().filename() != "state.json")
        files[e.path().filename().string()] = file_checksum(e.path());
    state["files"] = files;
    seal_checkpoint_state(state);
    write_json_file((tmp / "state.json").string(), state);
    fs::remove_all(old);
    if (fs::exists(dir)) fs::rename(dir, old);
    fs::rename(tmp, dir);
    fs::remove_all(old);
  } catch (const std::exception& e) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw InputError("cannot write checkpoint '" + dir + "': " + e.what());
  }
}

/// The state of the checkpoint in `dir`, its files checked against their checksums; nullopt where `dir` holds no
/// checkpoint. A checkpoint written before checksums were recorded is read unchecked. Throws CorruptCheckpoint
/// naming the first file that differs.
inline std::optional<json> read_checkpoint_state(const std::string& dir) {
  namespace fs = std::filesystem;
  if (dir.empty()) return std::nullopt;
  const fs::path state_path = fs::path(dir) / "state.json";
  // A kill between the two renames of write_checkpoint_dir leaves the previous checkpoint as `<dir>.old`.
  if (!fs::exists(state_path) && fs::exists(fs::path(dir + ".old") / "state.json")) {
    fs::remove_all(dir);
    fs::rename(dir + ".old", dir);
  }
  if (!fs::exists(state_path)) return std::nullopt;
  json state;
  try {
    state = read_json_file(state_path.string());
  } catch (const InputError& e) {
    throw CorruptCheckpoint(std::string("checkpoint '") + state_path.string() + "' is corrupt: " + e.what());
  }
  if (!state.is_object()) throw CorruptCheckpoint("checkpoint '" + state_path.string() + "' is not a JSON object");
  if (!state.contains("checksum")) return state;  // written before checksums were recorded
  json rest = state;
  rest.erase("checksum");
  if (!state["checksum"].is_string() || state["checksum"].get<std::string>() != hex64(fnv1a64(rest.dump())))
    throw CorruptCheckpoint("checkpoint '" + state_path.string() + "' is corrupt: its checksum does not match");
  if (!state.contains("files") || !state["files"].is_object())
    throw CorruptCheckpoint("checkpoint '" + state_path.string() + "' has no file checksums");
  for (const auto& [name, sum] : state["files"].items()) {
    const fs::path p = fs::path(dir) / name;
    if (!fs::is_regular_file(p)) throw CorruptCheckpoint("checkpoint file '" + p.string() + "' is missing");
    if (!sum.is_string() || file_checksum(p) != sum.get<std::string>())
      throw CorruptCheckpoint("checkpoint file '" + p.string() + "' is corrupt: its checksum does not match");
  }
  return state;
}

/// The checkpoint to resume a training from. A corrupt one is moved aside to `<dir>.corrupt` (kept for inspection)
/// with a warning naming the file, and training starts over: a training is deterministic, so a fresh start ends
/// in the same run file as the resumed one would, only later.
inline std::optional<json> checkpoint_to_resume(const std::string& dir) {
  try {
    return read_checkpoint_state(dir);
  } catch (const CorruptCheckpoint& e) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::remove_all(dir + ".corrupt", ec);
    fs::rename(dir, dir + ".corrupt", ec);
    std::fprintf(stderr, "osil-bench: warning: %s; moved to '%s.corrupt', training starts over\n", e.what(),
                 dir.c_str());
    return std::nullopt;
  }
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
