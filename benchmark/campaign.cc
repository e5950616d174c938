// SPDX-License-Identifier: MIT
#include "benchmark/campaign.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>

#include "benchmark/claim.h"
#include "benchmark/provenance.h"
#include "metrics/scores.h"
#include "suites/core/error.h"
#include "suites/core/io.h"

namespace osil {
namespace {

[[noreturn]] void bad_plan(const std::string& path, const std::string& what) {
  throw InputError("plan file '" + path + "': " + what);
}

std::string joined(const std::vector<std::string>& items, const char* sep) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : sep) + s;
  return out;
}

json cell_to_json(const PlanCell& pc) {
  const Cell& c = pc.cell;
  json j = {{"suite", c.suite},
            {"setting", c.setting},
            {"learner", c.learner},
            {"variant", c.variant},
            {"learner_options", pc.learner_options},
            {"budget", pc.budget},
            {"seed", c.seed},
            {"splits", c.splits},
            {"learner_config_hash", c.learner_config_hash},
            {"path", c.path}};
  return j;
}

PlanCell cell_from_json(const std::string& path, size_t index, const json& j) {
  const std::string where = "cell " + std::to_string(index) + ": ";
  if (!j.is_object()) bad_plan(path, where + "not an object");
  const auto text = [&](const char* key, bool required) -> std::string {
    if (!j.contains(key)) {
      if (required)
        bad_plan(path, where + "field '" + key + "' is missing (write plans with `osil-bench plan --write`)");
      return "";
    }
    if (!j[key].is_string()) bad_plan(path, where + "field '" + key + "' must be a string");
    return j[key].get<std::string>();
  };
  const auto strings = [&](const char* key) {
    std::vector<std::string> out;
    if (!j.contains(key)) return out;
    if (!j[key].is_array()) bad_plan(path, where + "field '" + key + "' must be an array of strings");
    for (const json& s : j[key]) {
      if (!s.is_string()) bad_plan(path, where + "field '" + key + "' must be an array of strings");
      out.push_back(s.get<std::string>());
    }
    return out;
  };
  PlanCell pc;
  pc.cell.suite = text("suite", true);
  pc.cell.setting = text("setting", true);
  pc.cell.learner = text("learner", true);
  pc.cell.variant = text("variant", false);
  pc.cell.path = text("path", true);
  pc.cell.learner_config_hash = text("learner_config_hash", true);
  pc.budget = text("budget", true);
  if (!j.contains("seed") || !j["seed"].is_number_integer() || j["seed"].get<long long>() < 0 ||
      j["seed"].get<long long>() > 1000000)
    bad_plan(path, where + "field 'seed' must be an integer in 0..1000000");
  pc.cell.seed = j["seed"].get<int>();
  pc.cell.splits = strings("splits");
  if (pc.cell.splits.empty()) bad_plan(path, where + "field 'splits' is missing or empty");
  pc.learner_options = strings("learner_options");
  try {
    validate_variant(pc.cell.variant);
    parse_splits(joined(pc.cell.splits, ","));
    parse_learner_options(pc.learner_options);
  } catch (const InputError& e) {
    bad_plan(path, where + e.what());
  }
  return pc;
}

// The request that runs exactly one plan cell.
RunRequest request_for(const PlanCell& pc, const std::string& out_dir) {
  RunRequest req;
  req.suite = pc.cell.suite;
  req.settings = {pc.cell.setting};
  req.learner = pc.cell.learner;
  req.variant = pc.cell.variant;
  req.seeds = 1;
  req.first_seed = pc.cell.seed;
  req.budget = pc.budget;
  req.out_dir = out_dir;
  req.splits = joined(pc.cell.splits, ",");
  req.learner_options = parse_learner_options(pc.learner_options);
  req.force = true;  // the campaign decided that it runs
  req.write_summaries = false;
  req.claim_cells = false;  // the campaign claims each cell itself
  return req;
}

}  // namespace

PlanFile read_plan_file(const std::string& path) {
  const json j = read_json_file(path);
  if (string_field(j, "kind") != "osil-bench-plan") bad_plan(path, "kind is not 'osil-bench-plan'");
  if (j.contains("description") && !j["description"].is_string()) bad_plan(path, "field 'description' must be text");
  if (!j.contains("protocol_version") || !j["protocol_version"].is_number_integer())
    bad_plan(path, "field 'protocol_version' is missing");
  if (j["protocol_version"].get<int>() != kProtocolVersion)
    bad_plan(path, "protocol " + std::to_string(j["protocol_version"].get<int>()) + ", but this osil-bench runs " +
                       std::to_string(kProtocolVersion));
  if (!j.contains("out") || !j["out"].is_string() || j["out"].get<std::string>().empty())
    bad_plan(path, "field 'out' (the output folder its paths live under) is missing");
  if (!j.contains("cells") || !j["cells"].is_array()) bad_plan(path, "field 'cells' must be an array");
  PlanFile pf;
  pf.description = string_field(j, "description");
  pf.out_dir = j["out"].get<std::string>();
  for (size_t i = 0; i < j["cells"].size(); ++i) pf.cells.push_back(cell_from_json(path, i, j["cells"][i]));
  const std::string prefix = (std::filesystem::path(pf.out_dir) / "").string();
  for (size_t i = 0; i < pf.cells.size(); ++i)
    if (pf.cells[i].cell.path.rfind(prefix, 0) != 0)
      bad_plan(path, "cell " + std::to_string(i) + ": path '" + pf.cells[i].cell.path + "' is not under '" +
                         pf.out_dir + "'");
  return pf;
}

std::vector<PlanCell> add_to_plan_file(const std::string& path, const RunRequest& request,
                                       const std::string& description) {
  if (!request.model_dir.empty()) throw InputError("a plan cell trains: --model has no place in a plan");
  PlanFile pf;
  pf.out_dir = request.out_dir;
  if (std::filesystem::exists(path)) {
    pf = read_plan_file(path);
    if (std::filesystem::path(pf.out_dir).lexically_normal() !=
        std::filesystem::path(request.out_dir).lexically_normal())
      throw InputError("plan file '" + path + "' writes under '" + pf.out_dir + "', not '" + request.out_dir +
                       "' (give --out " + pf.out_dir + ")");
  }
  if (!description.empty()) pf.description = description;
  std::vector<std::string> options;
  for (const auto& [k, v] : request.learner_options) options.push_back(k + "=" + v);
  std::vector<PlanCell> added;
  for (const Cell& c : plan(request)) {
    PlanCell pc{c, request.budget, options};
    pc.cell.cell_id.clear();  // an id names a commit too; a plan outlives commits
    auto same =
        std::find_if(pf.cells.begin(), pf.cells.end(), [&](const PlanCell& o) { return o.cell.path == c.path; });
    if (same != pf.cells.end())
      *same = pc;
    else
      pf.cells.push_back(pc);
    added.push_back(pc);
  }
  json j = {{"kind", "osil-bench-plan"},
            {"protocol_version", kProtocolVersion},
            {"description", pf.description},
            {"out", pf.out_dir},
            {"cells", json::array()}};
  for (const PlanCell& pc : pf.cells) j["cells"].push_back(cell_to_json(pc));
  write_json_file(path, j);
  return added;
}

std::string cell_missing_reason(const PlanCell& pc) {
  const Cell& c = pc.cell;
  if (!std::filesystem::exists(c.path)) return "no run file";
  json r;
  try {
    r = read_json_file(c.path);
  } catch (const InputError& e) {
    return std::string("unreadable run file (") + e.what() + ")";
  }
  if (string_field(r, "status") != "ok") return "the run file's status is not ok";
  if (!r.contains("spec") || !r["spec"].is_object()) return "the run file has no spec";
  const json& s = r["spec"];
  if (s.contains("model")) return "the run file scores a saved model, not a training of this cell";
  const auto differs = [&](const char* field, const json& have, const json& want) -> std::string {
    return have == want ? ""
                        : std::string("the run file's ") + field + " is " + have.dump() + ", the plan's " + want.dump();
  };
  const std::string hash =
      s.contains("plan_config_hash") ? string_field(s, "plan_config_hash") : string_field(s, "learner_config_hash");
  for (const std::string& why :
       {differs("learner", s.value("learner", json()), c.learner),
        differs("variant", s.value("variant", json("")), c.variant),
        differs("setting", s.value("setting", json()), c.setting), differs("seed", s.value("seed", json()), c.seed),
        differs("budget", s.contains("budget") ? s["budget"].value("name", json()) : json(), pc.budget),
        differs("learner configuration", hash, c.learner_config_hash),
        differs("splits", s.value("splits", json()), c.splits)})
    if (!why.empty()) return why;
  return "";
}

int run_plan(const PlanRunOptions& options) {
  if (options.shard_count < 1 || options.shard_index < 0 || options.shard_index >= options.shard_count)
    throw InputError("--shard must be i/n with 0 <= i < n");
  const PlanFile pf = read_plan_file(options.plan_path);
  // Every cell must still mean what the plan says: the learner's configuration under this code resolves to the
  // planned hash, and the path is where this code writes it. A plan made by other defaults is refused up front.
  for (size_t i = 0; i < pf.cells.size(); ++i) {
    const PlanCell& pc = pf.cells[i];
    const std::vector<Cell> now = plan(request_for(pc, pf.out_dir));
    if (now.size() != 1 || now[0].path != pc.cell.path)
      bad_plan(options.plan_path, "cell " + std::to_string(i) + ": this code writes it to '" +
                                      (now.empty() ? std::string("?") : now[0].path) + "', not '" + pc.cell.path + "'");
    if (now[0].learner_config_hash != pc.cell.learner_config_hash)
      bad_plan(options.plan_path, "cell " + std::to_string(i) + " (" + pc.cell.path +
                                      "): its options resolve to configuration " + now[0].learner_config_hash +
                                      " under this code, the plan has " + pc.cell.learner_config_hash +
                                      " (the learner's defaults changed: write a new plan)");
  }
  const auto row_of = [&](const PlanCell& pc) {
    return metrics::learner_label(pc.cell.learner, pc.cell.variant, pc.budget);
  };
  std::set<std::string> plan_rows;
  for (const PlanCell& pc : pf.cells) plan_rows.insert(row_of(pc));
  for (const std::string& want : options.rows)
    if (plan_rows.count(want) == 0)
      throw InputError(
          "--plan-row '" + want + "': plan '" + options.plan_path +
          "' has no cell of that row; its rows: " + join(std::vector<std::string>(plan_rows.begin(), plan_rows.end())));
  std::set<int> plan_seeds;
  for (const PlanCell& pc : pf.cells) plan_seeds.insert(pc.cell.seed);
  for (int want : options.seeds)
    if (plan_seeds.count(want) == 0) {
      std::vector<std::string> seeds;
      for (int s : plan_seeds) seeds.push_back(std::to_string(s));
      throw InputError("--plan-seed " + std::to_string(want) + ": plan '" + options.plan_path +
                       "' has no cell of that seed; its seeds: " + join(seeds));
    }
  const std::set<std::string> wanted(options.rows.begin(), options.rows.end());
  const std::set<int> wanted_seeds(options.seeds.begin(), options.seeds.end());
  const auto selected = [&](const PlanCell& pc) {
    return (wanted.empty() || wanted.count(row_of(pc)) > 0) &&
           (wanted_seeds.empty() || wanted_seeds.count(pc.cell.seed) > 0);
  };
  // Shards split the whole plan (so that every worker agrees on them), then the row and seed filters apply.
  std::vector<size_t> order;
  for (size_t i = 0; i < pf.cells.size(); ++i)
    if (static_cast<int>(i % static_cast<size_t>(options.shard_count)) == options.shard_index && selected(pf.cells[i]))
      order.push_back(i);
  // Seed-major, then setting-major (settings in the order the plan first names them): a partial campaign has whole
  // seeds, and within a seed every learner of a setting before the next setting.
  std::map<std::string, size_t> setting_rank;
  for (const PlanCell& pc : pf.cells) setting_rank.emplace(pc.cell.suite + "|" + pc.cell.setting, setting_rank.size());
  const auto rank = [&](size_t i) {
    return std::make_pair(pf.cells[i].cell.seed,
                          setting_rank.at(pf.cells[i].cell.suite + "|" + pf.cells[i].cell.setting));
  };
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return rank(a) < rank(b); });

  int done = 0, ran = 0, failed = 0, elsewhere = 0;
  for (size_t k = 0; k < order.size(); ++k) {
    const PlanCell& pc = pf.cells[order[k]];
    const std::string label = pc.cell.suite + " " + pc.cell.setting + " " +
                              metrics::learner_label(pc.cell.learner, pc.cell.variant, pc.budget) + " seed " +
                              std::to_string(pc.cell.seed);
    const std::string reason = options.force ? std::string("--force") : cell_missing_reason(pc);
    if (reason.empty()) {
      ++done;
      continue;
    }
    if (options.dry_run) {
      const ClaimHolder h =
          std::filesystem::exists(claim_path(pc.cell)) ? read_claim(claim_path(pc.cell)) : ClaimHolder{};
      std::printf("%s: %s%s\n", label.c_str(), reason.c_str(),
                  h.host.empty() ? ""
                                 : (" (claimed by " + h.host + ":" + std::to_string(h.pid) +
                                    (h.gone ? ", gone: will be taken over)" : ")"))
                                       .c_str());
      continue;
    }
    ClaimHolder holder;
    if (!options.force && !try_claim(pc.cell, &holder)) {
      ++elsewhere;
      std::fprintf(stderr, "osil-bench: %s: claimed by %s:%ld, skipped\n", label.c_str(), holder.host.c_str(),
                   holder.pid);
      continue;
    }
    ClaimGuard guard{options.force ? std::string() : claim_path(pc.cell)};
    // Another worker may have finished it between our check and our claim.
    if (!options.force && cell_missing_reason(pc).empty()) {
      ++done;
      continue;
    }
    std::fprintf(stderr, "osil-bench: [%zu/%zu] %s (%s)\n", k + 1, order.size(), label.c_str(), reason.c_str());
    const auto t0 = std::chrono::steady_clock::now();
    RunRequest req = request_for(pc, pf.out_dir);
    req.progress = options.progress;
    int cell_failed = 0;
    try {
      cell_failed = run(req);
    } catch (const InputError& e) {
      std::fprintf(stderr, "osil-bench: %s failed: %s\n", label.c_str(), e.what());
      cell_failed = 1;
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "osil-bench: %s %s in %.0f s\n", label.c_str(), cell_failed ? "FAILED" : "finished", s);
    ++ran;
    failed += cell_failed ? 1 : 0;
  }
  if (!options.dry_run)
    std::fprintf(stderr,
                 "osil-bench: plan %s: %zu cells in this shard, %d already done, %d run (%d failed), %d claimed by "
                 "other workers\n",
                 options.plan_path.c_str(), order.size(), done, ran, failed, elsewhere);
  return failed;
}

}  // namespace osil
