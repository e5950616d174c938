// SPDX-License-Identifier: MIT
#include "benchmark/verify.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>

#include "benchmark/runner.h"
#include "metrics/leaderboard.h"
#include "metrics/schema.h"
#include "metrics/scores.h"
#include "suites/core/error.h"
#include "suites/core/io.h"
#include "suites/core/rng.h"
#include "suites/core/suite.h"

namespace osil {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> run_files(const std::vector<std::string>& paths) {
  std::vector<std::string> out;
  for (const std::string& p : paths) {
    if (!fs::exists(p)) throw InputError("verify: '" + p + "' does not exist");
    if (fs::is_regular_file(p)) {
      out.push_back(p);
      continue;
    }
    for (const auto& e : fs::recursive_directory_iterator(p)) {
      const std::string name = e.path().filename().string();
      // Run files are seed_<k>.json; models, checkpoints and curves live beside them under other names.
      if (e.is_regular_file() && name.rfind("seed_", 0) == 0 && e.path().extension() == ".json")
        out.push_back(e.path().string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// The first place two JSON values differ ("" when equal), for a message a reader can act on.
std::string first_difference(const json& stored, const json& recomputed, const std::string& path) {
  if (stored == recomputed) return "";
  if (stored.is_object() && recomputed.is_object()) {
    for (const auto& [k, v] : recomputed.items()) {
      if (!stored.contains(k)) return path + "." + k + " is missing";
      const std::string d = first_difference(stored[k], v, path + "." + k);
      if (!d.empty()) return d;
    }
    for (const auto& [k, v] : stored.items())
      if (!recomputed.contains(k)) return path + "." + k + " has no episodes behind it";
  }
  return path + " is " + stored.dump() + " but the episodes give " + recomputed.dump();
}

}  // namespace

VerifyReport verify_runs(const VerifyOptions& options) {
  const std::string schema_path =
      options.schema_path.empty()
          ? data_path("schema/run.schema.json", std::string(OSIL_SOURCE_DIR) + "/docs/schema/run.schema.json")
          : options.schema_path;
  const json schema = read_json_file(schema_path);
  VerifyReport report;
  // What a run is checked against, per regenerated dataset ("suite|setting|seed|scale"): its checksum, and each
  // split's demo ids with each demo's world (kept instead of the dataset, whose demos can take hundreds of MB).
  struct RegeneratedDataset {
    std::string checksum;
    std::map<std::string, std::map<int, int>> split_worlds;  // split -> demo id -> Variant::world
  };
  std::map<std::string, RegeneratedDataset> datasets;
  for (const std::string& file : run_files(options.paths)) {
    const auto problem = [&](const std::string& what) { report.problems.push_back(file + ": " + what); };
    json r;
    try {
      r = read_json_file(file);
    } catch (const std::exception& e) {
      problem(e.what());
      continue;
    }
    if (string_field(r, "kind") != "osil-bench-run") continue;  // a summary or another file
    ++report.files;
    // Schema version 1 (protocol 1's development runs) predates the published schema; the rest is checked alike.
    if (r.value("schema_version", 0) == metrics::kRunSchemaVersion)
      for (const std::string& e : metrics::validate_schema(r, schema)) problem("schema: " + e);
    else
      ++report.unversioned;
    if (string_field(r, "status") != "ok") {
      problem("status is " + (r.contains("status") ? r["status"].dump() : std::string("missing")) + ", not ok");
      continue;
    }
    try {
      metrics::validate_run(r, file);  // the fields read below, each of its type (a damaged file is a problem)
      if (r.contains("dataset") && r["dataset"].contains("seed") && !r["dataset"]["seed"].is_number_unsigned())
        throw InputError("dataset.seed is not a non-negative integer");
      const json& spec = r.at("spec");
      // 1. The metrics are what the episode table gives.
      const std::vector<metrics::EpisodeRecord> episodes = metrics::episodes_from_json(r.at("episodes"));
      const std::string diff = first_difference(r.at("metrics"), metrics::summarize(episodes), "metrics");
      if (!diff.empty()) problem(diff);
      // 2. Every episode ran on the protocol's seed for its (run seed, setting, split, demo, episode).
      const int run_seed = spec.at("seed").get<int>();
      const std::string setting = spec.at("setting").get<std::string>();
      int wrong_seeds = 0;
      for (const metrics::EpisodeRecord& e : episodes)
        wrong_seeds += e.seed != episode_seed(run_seed, setting, e.split, e.demo, e.episode);
      if (wrong_seeds > 0)
        problem(std::to_string(wrong_seeds) + " of " + std::to_string(episodes.size()) +
                " episodes have a seed other than the protocol's");
      // 3. The recorded configuration reproduces the cell id. The id hashes the configuration before the learner
      // saw the env; a learner that resolves options at setup (DDT's position prior) or a --model run records the
      // resolved or trained one, whose hash then differs from plan_config_hash: those ids cannot be recomputed.
      const json& config = spec.at("learner_config");
      if (hex64(fnv1a64(config.dump())) == string_field(spec, "plan_config_hash")) {
        const json& dataset = r.at("dataset");
        const std::string source = string_field(dataset, "source", "generated");
        ++report.cell_ids_checked;
        const std::string want =
            cell_id({spec.at("suite"), setting, spec.at("setting_config"), spec.at("learner"), config, run_seed,
                     spec.at("budget"), r.at("protocol").at("version"), spec.at("splits"),
                     source == "generated" ? dataset.at("seed") : json(source),
                     r.at("provenance").at("producer").at("git_commit"), string_field(spec, "variant"),
                     spec.contains("model") ? spec["model"].at("path").get<std::string>() : ""});
        if (string_field(r, "cell_id") != want)
          problem("cell_id " + string_field(r, "cell_id") + " is not what its recorded configuration gives (" + want +
                  ")");
      }
      // 4. The dataset it ran on is the one its suite generates (the checksum covers every demo and split).
      // Older schema versions ran under an older protocol, whose datasets differ by design (protocol 2 added the
      // val splits), so only current files can be held to today's generator.
      const bool current = r.value("schema_version", 0) == metrics::kRunSchemaVersion;
      if (options.datasets && current && string_field(r.at("dataset"), "source", "generated") == "generated") {
        const json& dataset = r.at("dataset");
        const std::string key = spec.at("suite").get<std::string>() + "|" + setting + "|" +
                                std::to_string(dataset.at("seed").get<uint64_t>()) + "|" +
                                dataset.at("scale").get<std::string>();
        auto it = datasets.find(key);
        if (it == datasets.end()) {
          const auto suite = SuiteRegistry::instance().create(spec.at("suite").get<std::string>());
          const Dataset d = suite->generate_dataset(setting, dataset.at("seed").get<uint64_t>(),
                                                    dataset.at("scale").get<std::string>());
          RegeneratedDataset regenerated;
          regenerated.checksum = dataset_to_json(d).at("checksum").get<std::string>();
          for (const auto& [split, ids] : d.splits)
            for (const Demo* demo : d.split(split)) regenerated.split_worlds[split][demo->id] = demo->variant.world;
          it = datasets.emplace(key, std::move(regenerated)).first;
          ++report.datasets_checked;
        }
        if (string_field(dataset, "checksum") != it->second.checksum) {
          problem("dataset checksum " + string_field(dataset, "checksum") + " differs from the regenerated dataset's " +
                  it->second.checksum + " (the suite's generator changed since this run)");
        } else {
          // 5. Every episode ran on a demo of its split, and its recorded world is that demo's (VPAM's map, the
          // multi-task setting's task): a per-map or per-task table read from the column can then be trusted.
          int foreign = 0, wrong_worlds = 0;
          std::string first_foreign;
          const auto demo_world = [&](const metrics::EpisodeRecord& e) -> std::optional<int> {
            const auto split = it->second.split_worlds.find(e.split);
            if (split == it->second.split_worlds.end()) return std::nullopt;
            const auto demo = split->second.find(e.demo);
            if (demo == split->second.end()) return std::nullopt;
            return demo->second;
          };
          for (const metrics::EpisodeRecord& e : episodes) {
            const std::optional<int> world = demo_world(e);
            if (!world) {
              if (foreign++ == 0) first_foreign = "demo " + std::to_string(e.demo) + " of split " + e.split;
              continue;
            }
            wrong_worlds += e.world >= 0 && e.world != *world;
          }
          if (foreign > 0)
            problem(std::to_string(foreign) + " of " + std::to_string(episodes.size()) +
                    " episodes ran on a demo their split does not hold in the regenerated dataset (first: " +
                    first_foreign + ")");
          if (wrong_worlds > 0)
            problem(std::to_string(wrong_worlds) + " of " + std::to_string(episodes.size()) +
                    " episodes record a world other than their demo's");
        }
      }
    } catch (const std::exception& e) {
      problem(std::string("malformed: ") + e.what());
    }
  }
  return report;
}

}  // namespace osil
