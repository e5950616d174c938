// SPDX-License-Identifier: MIT
#include "metrics/scores.h"

#include <algorithm>
#include <limits>
#include <map>

#include "suites/core/error.h"

namespace osil::metrics {
namespace {

struct Acc {
  int n = 0, success = 0, death = 0, timeout = 0, unstable = 0, success_steps = 0;
  double ret = 0, steps = 0, disturbances = 0;
  void add(const EpisodeRecord& e) {
    ++n;
    success += e.success;
    death += e.death;
    timeout += e.timeout;
    unstable += e.unstable;
    ret += e.ret;
    steps += e.steps;
    disturbances += e.disturbances;
    if (e.success) success_steps += e.steps;
  }
  json to_json(bool with_unstable) const {
    const double d = n > 0 ? n : 1;
    json j = {{"episodes", n},
              {"success_rate", success / d},
              {"death_rate", death / d},
              {"timeout_rate", timeout / d},
              {"return_mean", ret / d},
              {"steps_mean", steps / d},
              {"success_steps_mean", success > 0 ? json(static_cast<double>(success_steps) / success) : json(nullptr)},
              {"disturbances_mean", disturbances / d}};
    if (with_unstable) j["unstable_rate"] = unstable / d;
    return j;
  }
};

bool any_unstable(const std::vector<EpisodeRecord>& episodes) {
  return std::any_of(episodes.begin(), episodes.end(), [](const EpisodeRecord& e) { return e.unstable; });
}

}  // namespace

json summarize(const std::vector<EpisodeRecord>& episodes) {
  const bool with_unstable = any_unstable(episodes);
  std::map<std::string, std::map<std::string, Acc>> acc;
  for (const EpisodeRecord& e : episodes) {
    acc[e.split]["all"].add(e);
    acc[e.split][e.disturbances > 0 ? "disturbed" : "undisturbed"].add(e);
  }
  json out = json::object();
  for (const auto& [split, conds] : acc)
    for (const auto& [cond, a] : conds) out[split][cond] = a.to_json(with_unstable);
  return out;
}

json episodes_to_json(const std::vector<EpisodeRecord>& episodes) {
  json j = {{"split", json::array()},       {"demo", json::array()},    {"episode", json::array()},
            {"seed", json::array()},        {"success", json::array()}, {"death", json::array()},
            {"timeout", json::array()},     {"return", json::array()},  {"steps", json::array()},
            {"disturbances", json::array()}};
  for (const EpisodeRecord& e : episodes) {
    j["split"].push_back(e.split);
    j["demo"].push_back(e.demo);
    j["episode"].push_back(e.episode);
    j["seed"].push_back(e.seed);
    j["success"].push_back(e.success ? 1 : 0);
    j["death"].push_back(e.death ? 1 : 0);
    j["timeout"].push_back(e.timeout ? 1 : 0);
    j["return"].push_back(e.ret);
    j["steps"].push_back(e.steps);
    j["disturbances"].push_back(e.disturbances);
  }
  if (!episodes.empty() &&
      std::all_of(episodes.begin(), episodes.end(), [](const EpisodeRecord& e) { return e.world >= 0; })) {
    json& w = j["world"] = json::array();
    for (const EpisodeRecord& e : episodes) w.push_back(e.world);
  }
  if (any_unstable(episodes)) {
    json& u = j["unstable"] = json::array();
    for (const EpisodeRecord& e : episodes) u.push_back(e.unstable ? 1 : 0);
  }
  return j;
}

namespace {

// An episode table's integer cell: a whole number in [lo, hi] (a float there, or an out-of-range integer, would be
// converted with undefined behaviour).
int64_t integer_cell(const json& v, const char* column, size_t row, int64_t lo, int64_t hi) {
  if (!v.is_number_integer() || (v.is_number_unsigned() && v.get<uint64_t>() > static_cast<uint64_t>(hi)) ||
      (!v.is_number_unsigned() && (v.get<int64_t>() < lo || v.get<int64_t>() > hi)))
    throw InputError(std::string("episode column '") + column + "' row " + std::to_string(row) +
                     " is not an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v.is_number_unsigned() ? static_cast<int64_t>(v.get<uint64_t>()) : v.get<int64_t>();
}

}  // namespace

std::vector<EpisodeRecord> episodes_from_json(const json& j) {
  std::vector<EpisodeRecord> out;
  try {
    const size_t n = j.at("split").size();
    for (const char* k : {"demo", "episode", "seed", "success", "death", "timeout", "return", "steps", "disturbances"})
      if (j.at(k).size() != n) throw InputError(std::string("episode column '") + k + "' has the wrong length");
    const bool has_world = j.contains("world");
    if (has_world && (!j["world"].is_array() || j["world"].size() != n))
      throw InputError("episode column 'world' has the wrong length");
    const bool has_unstable = j.contains("unstable");
    if (has_unstable && (!j["unstable"].is_array() || j["unstable"].size() != n))
      throw InputError("episode column 'unstable' has the wrong length");
    for (size_t i = 0; i < n; ++i) {
      EpisodeRecord e;
      constexpr int64_t kIntMax = std::numeric_limits<int>::max();
      e.split = j["split"][i].get<std::string>();
      e.demo = static_cast<int>(integer_cell(j["demo"][i], "demo", i, 0, kIntMax));
      e.episode = static_cast<int>(integer_cell(j["episode"][i], "episode", i, 0, kIntMax));
      if (!j["seed"][i].is_number_unsigned())
        throw InputError("episode column 'seed' row " + std::to_string(i) + " is not a non-negative integer");
      e.seed = j["seed"][i].get<uint64_t>();
      e.success = integer_cell(j["success"][i], "success", i, 0, 1) != 0;
      e.death = integer_cell(j["death"][i], "death", i, 0, 1) != 0;
      e.timeout = integer_cell(j["timeout"][i], "timeout", i, 0, 1) != 0;
      if (!j["return"][i].is_number())
        throw InputError("episode column 'return' row " + std::to_string(i) + " is not a number");
      e.ret = j["return"][i].get<double>();
      e.steps = static_cast<int>(integer_cell(j["steps"][i], "steps", i, 0, kIntMax));
      e.disturbances = static_cast<int>(integer_cell(j["disturbances"][i], "disturbances", i, 0, kIntMax));
      if (has_unstable) e.unstable = integer_cell(j["unstable"][i], "unstable", i, 0, 1) != 0;
      if (e.unstable && !e.death)
        throw InputError("episode row " + std::to_string(i) + " blew up (unstable) but is not a death");
      if (has_world) e.world = static_cast<int>(integer_cell(j["world"][i], "world", i, 0, kIntMax));
      out.push_back(e);
    }
  } catch (const json::exception& ex) {
    throw InputError(std::string("episode table is malformed: ") + ex.what());
  }
  return out;
}

}  // namespace osil::metrics
