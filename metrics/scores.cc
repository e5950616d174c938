// SPDX-License-Identifier: MIT
#include "metrics/scores.h"

#include <map>

#include "suites/core/error.h"

namespace osil::metrics {
namespace {

struct Acc {
  int n = 0, success = 0, death = 0, timeout = 0, success_steps = 0;
  double ret = 0, steps = 0, disturbances = 0;
  void add(const EpisodeRecord& e) {
    ++n;
    success += e.success;
    death += e.death;
    timeout += e.timeout;
    ret += e.ret;
    steps += e.steps;
    disturbances += e.disturbances;
    if (e.success) success_steps += e.steps;
  }
  json to_json() const {
    const double d = n > 0 ? n : 1;
    return {{"episodes", n},
            {"success_rate", success / d},
            {"death_rate", death / d},
            {"timeout_rate", timeout / d},
            {"return_mean", ret / d},
            {"steps_mean", steps / d},
            {"success_steps_mean", success > 0 ? json(static_cast<double>(success_steps) / success) : json(nullptr)},
            {"disturbances_mean", disturbances / d}};
  }
};

}  // namespace

json summarize(const std::vector<EpisodeRecord>& episodes) {
  std::map<std::string, std::map<std::string, Acc>> acc;
  for (const EpisodeRecord& e : episodes) {
    acc[e.split]["all"].add(e);
    acc[e.split][e.disturbances > 0 ? "disturbed" : "undisturbed"].add(e);
  }
  json out = json::object();
  for (const auto& [split, conds] : acc)
    for (const auto& [cond, a] : conds) out[split][cond] = a.to_json();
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
  return j;
}

std::vector<EpisodeRecord> episodes_from_json(const json& j) {
  std::vector<EpisodeRecord> out;
  try {
    const size_t n = j.at("split").size();
    for (const char* k : {"demo", "episode", "seed", "success", "death", "timeout", "return", "steps", "disturbances"})
      if (j.at(k).size() != n) throw InputError(std::string("episode column '") + k + "' has the wrong length");
    for (size_t i = 0; i < n; ++i) {
      EpisodeRecord e;
      e.split = j["split"][i].get<std::string>();
      e.demo = j["demo"][i].get<int>();
      e.episode = j["episode"][i].get<int>();
      e.seed = j["seed"][i].get<uint64_t>();
      e.success = j["success"][i].get<int>() != 0;
      e.death = j["death"][i].get<int>() != 0;
      e.timeout = j["timeout"][i].get<int>() != 0;
      e.ret = j["return"][i].get<double>();
      e.steps = j["steps"][i].get<int>();
      e.disturbances = j["disturbances"][i].get<int>();
      out.push_back(e);
    }
  } catch (const json::exception& ex) {
    throw InputError(std::string("episode table is malformed: ") + ex.what());
  }
  return out;
}

}  // namespace osil::metrics
