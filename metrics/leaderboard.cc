// SPDX-License-Identifier: MIT
#include "metrics/leaderboard.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "metrics/table.h"
#include "suites/core/demo.h"
#include "suites/core/error.h"
#include "suites/core/rng.h"

namespace osil::metrics {
namespace {

[[noreturn]] void bad(const std::string& source, const std::string& what) {
  throw InputError("run file '" + source + "': " + what);
}

std::string hex_of(const std::string& text) { return hex64(fnv1a64(text)); }

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

}  // namespace

void validate_run(const json& run, const std::string& source) {
  if (!run.is_object()) bad(source, "expected a JSON object");
  if (run.value("kind", "") != "osil-bench-run") bad(source, "field 'kind' must be \"osil-bench-run\"");
  if (!run.contains("schema_version") || !run["schema_version"].is_number_integer())
    bad(source, "field 'schema_version' is missing");
  const int v = run["schema_version"].get<int>();
  if (v < 1 || v > kRunSchemaVersion)
    bad(source, "schema_version " + std::to_string(v) + " is not supported (this build reads 1 to " +
                    std::to_string(kRunSchemaVersion) + ")");
  for (const char* k : {"cell_id", "status"})
    if (!run.contains(k) || !run[k].is_string()) bad(source, std::string("field '") + k + "' must be a string");
  if (!run.contains("spec") || !run["spec"].is_object()) bad(source, "field 'spec' is missing");
  for (const char* k : {"suite", "setting", "learner"})
    if (!run["spec"].contains(k) || !run["spec"][k].is_string())
      bad(source, std::string("field 'spec.") + k + "' must be a string");
  if (!run["spec"].contains("seed") || !run["spec"]["seed"].is_number_unsigned())
    bad(source, "field 'spec.seed' must be a non-negative integer");
  // The other fields the leaderboard reads, each of its type (a file edited by hand or damaged is named here, not
  // met as a type error while tabulating).
  const json& spec = run["spec"];
  for (const char* k : {"variant", "learner_config_hash", "plan_config_hash"})
    if (spec.contains(k) && !spec[k].is_string()) bad(source, std::string("field 'spec.") + k + "' must be a string");
  if (spec.contains("budget") &&
      (!spec["budget"].is_object() || (spec["budget"].contains("name") && !spec["budget"]["name"].is_string())))
    bad(source, "field 'spec.budget' must be an object with a string 'name'");
  if (spec.contains("evaluation") && !spec["evaluation"].is_object())
    bad(source, "field 'spec.evaluation' must be an object");
  if (run.contains("protocol") && (!run["protocol"].is_object() || (run["protocol"].contains("version") &&
                                                                    !run["protocol"]["version"].is_number_integer())))
    bad(source, "field 'protocol' must be an object with an integer 'version'");
  if (run["status"] != "ok") return;
  if (!run.contains("metrics") || !run["metrics"].is_object()) bad(source, "field 'metrics' is missing");
  for (const auto& [split, conds] : run["metrics"].items()) {
    if (!conds.is_object() || !conds.contains("all")) bad(source, "field 'metrics." + split + ".all' is missing");
    for (const auto& [cond, m] : conds.items()) {
      const std::string where = "metrics." + split + "." + cond;
      if (!m.is_object()) bad(source, "field '" + where + "' must be an object");
      for (const char* k : {"success_rate", "death_rate", "timeout_rate"}) {
        if (!m.contains(k)) {
          if (std::string(k) == "success_rate") bad(source, "field '" + where + ".success_rate' is missing");
          continue;
        }
        const double x = m[k].is_number() ? m[k].get<double>() : -1.0;
        if (!(x >= 0.0 && x <= 1.0)) bad(source, "field '" + where + "." + k + "' must be a number in [0, 1]");
      }
      if (m.contains("episodes") && !m["episodes"].is_number_unsigned())
        bad(source, "field '" + where + ".episodes' must be a non-negative integer");
    }
  }
  if (!run.contains("episodes")) return;
  const json& e = run["episodes"];
  if (!e.is_object()) bad(source, "field 'episodes' must be an object of columns");
  size_t rows = 0;
  bool first = true;
  for (const auto& [name, column] : e.items()) {
    if (!column.is_array()) bad(source, "field 'episodes." + name + "' must be an array");
    if (!first && column.size() != rows) bad(source, "the episode table's columns differ in length");
    rows = column.size(), first = false;
  }
  for (const char* k : {"split", "demo", "success"})
    if (!e.contains(k) && rows > 0) bad(source, std::string("the episode table has no '") + k + "' column");
  if (!e.contains("split")) return;
  for (size_t i = 0; i < rows; ++i) {
    if (!e["split"][i].is_string()) bad(source, "field 'episodes.split[" + std::to_string(i) + "]' must be a string");
    const json& d = e["demo"][i];
    if (!d.is_number_unsigned() || d.get<uint64_t>() > 1000000000u)
      bad(source, "field 'episodes.demo[" + std::to_string(i) + "]' must be a demo index");
    const json& ok = e["success"][i];
    if (!ok.is_number_unsigned() || ok.get<uint64_t>() > 1)
      bad(source, "field 'episodes.success[" + std::to_string(i) + "]' must be 0 or 1");
  }
}

namespace {
bool is_plan_file(const std::string& name) {
  return name.size() >= 9 && name.compare(name.size() - 9, 9, "plan.json") == 0;
}
void add_plan(const std::string& path, LoadedRuns& out) {
  const json plan = read_json_file(path);
  if (!plan.contains("cells") || !plan["cells"].is_array())
    throw InputError("plan file '" + path + "' has no 'cells' array");
  // A plan of an older protocol names cells that protocol no longer has.
  if (plan.value("protocol_version", 1) >= kProtocolVersion)
    for (const json& c : plan["cells"]) out.planned.push_back(c);
}
}  // namespace

LoadedRuns load_runs(const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  LoadedRuns out;
  std::vector<std::string> files;
  for (const std::string& in : inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<std::string> found;
      for (auto it = fs::recursive_directory_iterator(in, ec); !ec && it != fs::recursive_directory_iterator(); ++it) {
        if (!it->is_regular_file()) continue;
        const std::string p = it->path().string();
        const std::string name = it->path().filename().string();
        if (is_plan_file(name)) {
          add_plan(p, out);
        } else if (name.rfind("seed_", 0) == 0 && it->path().extension() == ".json") {
          found.push_back(p);
        }
      }
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::exists(in, ec) && is_plan_file(fs::path(in).filename().string())) {
      add_plan(in, out);  // one plan named: its cells alone, not every plan of its folder
    } else if (fs::exists(in, ec)) {
      files.push_back(in);
    } else {
      throw InputError("'" + in + "' does not exist (expected run files or folders of them)");
    }
  }
  for (const std::string& f : files) {
    json run = read_json_file(f);
    validate_run(run, f);
    out.runs.push_back(std::move(run));
    out.paths.push_back(f);
  }
  if (out.runs.empty()) throw InputError("no run files found in: " + join(inputs));
  return out;
}

std::string learner_label(const std::string& learner, const std::string& variant, const std::string& budget) {
  return (variant.empty() ? learner : learner + "+" + variant) +
         (budget.empty() || budget == kDefaultBudget ? "" : "@" + budget);
}

namespace {

int protocol_version(const json& run) {
  return run.contains("protocol") && run["protocol"].is_object() ? run["protocol"].value("version", 1) : 1;
}

// The configuration a run's scores belong to: the trained model's config, plus the evaluation options of a
// re-scored model (run --model with --learner-option), which make it another row.
std::string config_key(const json& spec) {
  std::string key = spec.value("learner_config_hash", std::string("?"));
  if (spec.contains("evaluation") && spec["evaluation"].contains("learner_options") &&
      !spec["evaluation"]["learner_options"].empty())
    key += "+" + hex_of(spec["evaluation"]["learner_options"].dump());
  return key;
}

// Per-demo success rates of one run on one split (condition "all"): demo id -> (successes, episodes).
std::map<int, std::pair<int, int>> per_demo_success(const json& run, const std::string& split) {
  std::map<int, std::pair<int, int>> out;
  if (!run.contains("episodes")) return out;
  const json& e = run["episodes"];
  if (!e.contains("split") || !e.contains("demo") || !e.contains("success")) return out;
  for (size_t i = 0; i < e["split"].size(); ++i) {
    if (e["split"][i] != split) continue;
    auto& [ok, n] = out[e["demo"][i].get<int>()];
    ok += e["success"][i].get<int>();
    ++n;
  }
  return out;
}

}  // namespace

json build_leaderboard(const LoadedRuns& loaded, const BootstrapDef& bootstrap) {
  // A learner run with several configurations (e.g. DDT with and without an option) is shown as one row per
  // configuration, labelled "learner#<first 6 hex digits of its config key>"; with one configuration, by its name.
  // A named variant (run --variant) is its own row, "learner+variant"; a budget other than quick too, "...@standard".
  const auto named = [](const json& s) {
    const std::string budget =
        s.contains("budget") && s["budget"].is_object() ? s["budget"].value("name", std::string()) : std::string();
    return learner_label(s["learner"].get<std::string>(), s.value("variant", std::string()), budget);
  };
  std::map<std::pair<std::string, std::string>, std::set<std::string>> configs;
  for (size_t i = 0; i < loaded.runs.size(); ++i) {
    const json& r = loaded.runs[i];
    if (protocol_version(r) < kProtocolVersion) continue;
    configs[{r["spec"]["suite"].get<std::string>(), named(r["spec"])}].insert(config_key(r["spec"]));
  }
  const auto label = [&](const json& s) {
    const std::string name = named(s);
    if (configs[{s["suite"].get<std::string>(), name}].size() < 2) return name;
    return name + "#" + config_key(s).substr(0, 6);
  };
  // (suite, setting, learner label) -> seed -> split -> the run that scored it. A cell's split is scored by one run:
  // byte-equal scores from two files (a copy) count once; different scores are an error naming both files.
  using Group = std::map<uint64_t, std::map<std::string, size_t>>;
  std::map<std::tuple<std::string, std::string, std::string>, Group> groups;
  json failed = json::array(), copies = json::array(), excluded = json::array();
  std::set<std::string> present;      // suite|setting|learner|config|seed of every ok run
  std::set<std::string> present_any;  // suite|setting|learner||seed of ok runs that do not name their plan config
  for (size_t i = 0; i < loaded.runs.size(); ++i) {
    const json& r = loaded.runs[i];
    const json& s = r["spec"];
    if (r["status"] != "ok") {  // before the protocol check: a failed run file records no protocol
      failed.push_back({{"path", loaded.paths[i]}, {"status", r["status"]}, {"error", r.value("error", "")}});
      continue;
    }
    if (protocol_version(r) < kProtocolVersion) {
      excluded.push_back({{"path", loaded.paths[i]},
                          {"reason", "protocol " + std::to_string(protocol_version(r)) +
                                         ": no validation split, its configuration was chosen on the splits it "
                                         "reports (a development-set number)"}});
      continue;
    }
    const auto key = std::make_tuple(s["suite"].get<std::string>(), s["setting"].get<std::string>(), label(s));
    const uint64_t seed = s["seed"].get<uint64_t>();
    // Plans name a cell by the config its options resolve to before setup (plan_config_hash); a run file that
    // does not record it (written before the field) fills any configuration of its learner.
    const std::string base = std::get<0>(key) + "|" + std::get<1>(key) + "|" + named(s) + "|";
    if (s.contains("plan_config_hash"))
      present.insert(base + s["plan_config_hash"].get<std::string>() + "|" + std::to_string(seed));
    else
      present_any.insert(base + "|" + std::to_string(seed));
    bool copy = false;
    for (const auto& [split, scores] : r["metrics"].items()) {
      auto& slot = groups[key][seed];
      const auto it = slot.find(split);
      if (it == slot.end()) {
        slot[split] = i;
        continue;
      }
      const json& other = loaded.runs[it->second];
      if (other["metrics"][split] != scores || per_demo_success(other, split) != per_demo_success(r, split))
        throw InputError("two different runs of one cell (" + std::get<0>(key) + " " + std::get<1>(key) + " " +
                         std::get<2>(key) + " seed " + std::to_string(seed) + ", split " + split + "): '" +
                         loaded.paths[it->second] + "' and '" + loaded.paths[i] +
                         "'; keep one, or give them different configurations");
      copy = true;
    }
    if (copy) copies.push_back(loaded.paths[i]);
  }
  json entries = json::array();
  // (suite, learner, role) -> per-task seed scores, for the aggregate IQM; val and test apart, seen in neither.
  std::map<std::tuple<std::string, std::string, std::string>, std::vector<std::vector<double>>> per_learner;
  for (const auto& [key, seeds] : groups) {
    const auto& [suite, setting, learner] = key;
    for (const std::string& split : osil::split_names()) {
      for (const char* cond : {"all", "disturbed", "undisturbed"}) {
        std::vector<double> success, death, timeout;
        std::vector<uint64_t> seed_list;
        std::vector<const json*> runs;
        int episodes = 0;
        for (const auto& [seed, by_split] : seeds) {
          if (!by_split.count(split)) continue;
          const json& run = loaded.runs[by_split.at(split)];
          const json& m = run["metrics"];
          if (!m[split].contains(cond)) continue;
          const json& c = m[split][cond];
          success.push_back(c["success_rate"].get<double>());
          death.push_back(c.value("death_rate", 0.0));
          timeout.push_back(c.value("timeout_rate", 0.0));
          episodes += c.value("episodes", 0);
          seed_list.push_back(seed);
          runs.push_back(&run);
        }
        if (success.empty()) continue;
        BootstrapDef b = bootstrap;
        const Interval ci = iqm_stratified_bootstrap({success}, b);
        json entry = {{"suite", suite},
                      {"setting", setting},
                      {"learner", learner},
                      {"split", split},
                      {"role", osil::split_role(split)},
                      {"condition", cond},
                      {"n_seeds", success.size()},
                      {"seeds", seed_list},
                      {"episodes", episodes},
                      {"success",
                       {{"per_seed", success},
                        {"mean", mean(success)},
                        {"se", standard_error(success)},
                        {"iqm", ci.point},
                        {"ci_low", ci.low},
                        {"ci_high", ci.high}}},
                      {"death_mean", mean(death)},
                      {"timeout_mean", mean(timeout)}};
        if (std::string(cond) == "all") {
          // Seeds and demos resampled: needs every seed's per-demo outcomes on the same demos.
          std::vector<std::vector<double>> rate;
          std::vector<int> demo_ids;
          bool same_demos = true;
          for (const json* run : runs) {
            const auto per_demo = per_demo_success(*run, split);
            std::vector<int> ids;
            std::vector<double> row;
            for (const auto& [demo, on] : per_demo) ids.push_back(demo), row.push_back(double(on.first) / on.second);
            if (rate.empty()) demo_ids = ids;
            same_demos &= !ids.empty() && ids == demo_ids;
            rate.push_back(std::move(row));
          }
          if (same_demos) {
            const Interval sd = seed_demo_bootstrap(rate, bootstrap, bootstrap.seed_demo_reps);
            entry["success"]["n_demos"] = demo_ids.size();
            entry["success"]["seed_demo_ci_low"] = sd.low;
            entry["success"]["seed_demo_ci_high"] = sd.high;
          }
          if (osil::is_val_split(split) || osil::is_test_split(split))
            per_learner[{suite, learner, osil::split_role(split)}].push_back(success);
        }
        entries.push_back(std::move(entry));
      }
    }
  }
  json aggregates = json::array();
  for (const auto& [key, tasks] : per_learner) {
    const Interval ci = iqm_stratified_bootstrap(tasks, bootstrap);
    size_t runs = 0;
    std::vector<double> all;
    for (const auto& t : tasks) runs += t.size(), all.insert(all.end(), t.begin(), t.end());
    aggregates.push_back({{"suite", std::get<0>(key)},
                          {"learner", std::get<1>(key)},
                          {"splits", std::get<2>(key)},
                          {"metric", "success_rate"},
                          {"tasks", tasks.size()},
                          {"runs", runs},
                          {"mean", mean(all)},
                          {"iqm", ci.point},
                          {"ci_low", ci.low},
                          {"ci_high", ci.high}});
  }
  // A planned cell is present when a run of its learner, configuration (where the plan names it) and seed is.
  json missing = json::array();
  std::set<std::string> seen_missing;
  for (const json& c : loaded.planned) {
    const std::string base = c.value("suite", "") + "|" + c.value("setting", "") + "|" +
                             learner_label(c.value("learner", ""), c.value("variant", ""), c.value("budget", "")) + "|";
    const std::string seed = "|" + std::to_string(c.value("seed", 0));
    bool found = present_any.count(base + seed) > 0;
    if (c.contains("learner_config_hash"))
      found |= present.count(base + c["learner_config_hash"].get<std::string>() + seed) > 0;
    else
      for (const std::string& p : present)
        found |= p.rfind(base, 0) == 0 && p.size() >= seed.size() &&
                 p.compare(p.size() - seed.size(), seed.size(), seed) == 0;
    if (!found && seen_missing.insert(base + c.value("learner_config_hash", std::string()) + seed).second)
      missing.push_back(c);
  }
  return {{"schema_version", kLeaderboardSchemaVersion},
          {"kind", "osil-bench-leaderboard"},
          {"generated_at", utc_now()},
          {"protocol_version", kProtocolVersion},
          {"bootstrap",
           {{"statistic", "IQM (25% trimmed mean) over runs x tasks"},
            {"method", "percentile, stratified over seeds within each task"},
            {"reps", bootstrap.reps},
            {"confidence", bootstrap.confidence},
            {"seed", bootstrap.seed},
            {"seed_demo", "per split: mean over seeds, seeds and demos resampled independently"},
            {"seed_demo_reps", bootstrap.seed_demo_reps}}},
          {"entries", entries},
          {"aggregates", aggregates},
          {"runs", loaded.paths},
          {"failed", failed},
          {"copies", copies},
          {"excluded", excluded},
          {"missing", missing}};
}

std::string format_leaderboard(const json& lb, const std::string& format) {
  if (format == "json") return lb.dump(1) + "\n";
  if (format != "text" && format != "md")
    throw InputError("unknown format '" + format +
                     "'; expected one of: text, md, json (the command line also writes html)");
  const bool md = format == "md";
  // Rows: (suite, setting, learner) for condition "all"; columns: splits.
  std::map<std::tuple<std::string, std::string, std::string>, std::map<std::string, const json*>> rows;
  std::map<std::tuple<std::string, std::string, std::string>, std::map<std::string, const json*>> cond_rows;
  std::set<std::string> used_splits;
  for (const json& e : lb["entries"]) {
    const auto key = std::make_tuple(e["suite"].get<std::string>(), e["setting"].get<std::string>(),
                                     e["learner"].get<std::string>());
    const std::string cond = e["condition"];
    if (cond == "all") {
      rows[key][e["split"].get<std::string>()] = &e;
      used_splits.insert(e["split"].get<std::string>());
    } else {
      cond_rows[key][e["split"].get<std::string>() + "/" + cond] = &e;
    }
  }
  std::vector<std::string> cols;
  for (const std::string& s : osil::split_names())
    if (used_splits.count(s)) cols.push_back(s);
  const auto cell = [&](const json* e) -> std::string {
    if (!e) return "-";
    const json& s = (*e)["success"];
    return fixed(s["mean"].get<double>()) + " ± " + fixed(s["se"].get<double>()) +
           " (n=" + std::to_string((*e)["n_seeds"].get<int>()) + ")";
  };
  // With the 95% range over seeds and demos, where the run files hold per-episode outcomes.
  const auto cell_ci = [&](const json* e) -> std::string {
    if (!e) return "-";
    const json& s = (*e)["success"];
    std::string out = fixed(s["mean"].get<double>()) + " ± " + fixed(s["se"].get<double>());
    if (s.contains("seed_demo_ci_low"))
      out +=
          " [" + fixed(s["seed_demo_ci_low"].get<double>()) + ", " + fixed(s["seed_demo_ci_high"].get<double>()) + "]";
    return out + " (n=" + std::to_string((*e)["n_seeds"].get<int>()) + ")";
  };
  std::ostringstream out;
  const auto print = [&](const std::vector<std::vector<std::string>>& t) { out << format_table(t, md); };
  // Validation (seen and the val splits: where configurations are chosen) and test apart, one table each.
  bool first = true;
  for (const char* role : {"val", "test"}) {
    std::vector<std::string> role_cols;
    for (const std::string& c : cols)
      if ((std::string(role) == "test") == osil::is_test_split(c)) role_cols.push_back(c);
    if (role_cols.empty()) continue;
    std::vector<std::vector<std::string>> table;
    std::vector<std::string> header = {"suite", "setting", "learner"};
    for (const std::string& c : role_cols) header.push_back(c);
    table.push_back(header);
    for (const auto& [key, by_split] : rows) {
      bool any = false;
      for (const std::string& c : role_cols) any |= by_split.count(c) > 0;
      if (!any) continue;
      std::vector<std::string> row = {std::get<0>(key), std::get<1>(key), std::get<2>(key)};
      for (const std::string& c : role_cols) row.push_back(cell_ci(by_split.count(c) ? by_split.at(c) : nullptr));
      table.push_back(row);
    }
    out << (first ? "" : "\n")
        << (std::string(role) == "val" ? "Training and validation splits (where a configuration is chosen)"
                                       : "Test splits (scored once a configuration is fixed)")
        << ": success rate, mean ± standard error over seeds [95% range resampling seeds and demos] (n seeds):\n\n";
    print(table);
    first = false;
  }

  // Disturbance conditions, only where some episode was disturbed.
  std::vector<std::vector<std::string>> ct = {{"suite", "setting", "learner"}};
  std::vector<std::string> ccols;
  for (const std::string& c : cols) {
    ccols.push_back(c + "/disturbed");
    ccols.push_back(c + "/undisturbed");
  }
  for (const std::string& c : ccols) ct[0].push_back(c);
  for (const auto& [key, by] : cond_rows) {
    bool any = false;
    for (const auto& [k, e] : by) any |= k.find("/disturbed") != std::string::npos;
    if (!any) continue;
    std::vector<std::string> row = {std::get<0>(key), std::get<1>(key), std::get<2>(key)};
    for (const std::string& c : ccols) row.push_back(cell(by.count(c) ? by.at(c) : nullptr));
    ct.push_back(row);
  }
  if (ct.size() > 1) {
    out << "\nBy condition: episodes where a disturbance (VPAM: >= 1 obstacle) was placed, and the rest:\n\n";
    print(ct);
  }
  if (!lb["aggregates"].empty()) {
    out << "\nAggregate over all settings, val and test splits apart (seen in neither): IQM ["
        << fixed(lb["bootstrap"]["confidence"].get<double>() * 100, 0) << "% stratified-bootstrap CI, "
        << lb["bootstrap"]["reps"].get<int>() << " reps, seed " << lb["bootstrap"]["seed"].get<uint64_t>() << "]:\n\n";
    std::vector<std::vector<std::string>> at = {
        {"suite", "learner", "splits", "tasks", "runs", "mean", "IQM", "95% CI"}};
    for (const json& a : lb["aggregates"])
      at.push_back({a["suite"], a["learner"], a.value("splits", "?"), std::to_string(a["tasks"].get<int>()),
                    std::to_string(a["runs"].get<int>()), fixed(a["mean"].get<double>(), 3),
                    fixed(a["iqm"].get<double>(), 3),
                    "[" + fixed(a["ci_low"].get<double>(), 3) + ", " + fixed(a["ci_high"].get<double>(), 3) + "]"});
    print(at);
  }
  if (!lb["missing"].empty()) {
    out << "\nMissing cells (planned, no result yet): " << lb["missing"].size() << "\n";
    for (const json& m : lb["missing"])
      out << "  " << m.value("suite", "?") << " " << m.value("setting", "?") << " "
          << learner_label(m.value("learner", "?"), m.value("variant", ""), m.value("budget", "")) << " seed "
          << m.value("seed", 0) << "\n";
  }
  if (lb.contains("excluded") && !lb["excluded"].empty())
    out << "\nExcluded: " << lb["excluded"].size()
        << " run file(s) of an older protocol (development-set numbers; see the leaderboard JSON)\n";
  if (lb.contains("copies") && !lb["copies"].empty())
    out << "\nCopies counted once: " << lb["copies"].size() << " run file(s) with the same scores as another\n";
  if (!lb["failed"].empty()) {
    out << "\nFailed runs: " << lb["failed"].size() << "\n";
    for (const json& f : lb["failed"])
      out << "  " << f["path"].get<std::string>() << ": " << f["error"].get<std::string>() << "\n";
  }
  return out.str();
}

}  // namespace osil::metrics
