// SPDX-License-Identifier: MIT
#include "metrics/compare.h"

#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "metrics/scores.h"
#include "metrics/table.h"
#include "suites/core/demo.h"
#include "suites/core/error.h"
#include "suites/core/rng.h"

namespace osil::metrics {
namespace {

using CellKey = std::tuple<std::string, std::string, uint64_t>;  // suite, setting, seed

std::string describe(const CellKey& k) {
  return std::get<0>(k) + " " + std::get<1>(k) + " seed " + std::to_string(std::get<2>(k));
}

std::string label(const json& spec) {
  const std::string hash = spec.value("learner_config_hash", "");
  return spec["learner"].get<std::string>() + (hash.empty() ? "" : "#" + hash.substr(0, 6));
}

// The learners of each side by name, with the configuration hash only where a name alone would not tell the sides
// (or one side's configurations) apart, as the leaderboard labels rows.
std::pair<json, json> side_labels(const std::set<std::pair<std::string, std::string>>& a,
                                  const std::set<std::pair<std::string, std::string>>& b) {
  std::map<std::string, std::set<std::string>> hashes;
  for (const auto* side : {&a, &b})
    for (const auto& [name, hash] : *side) hashes[name].insert(hash);
  const auto names = [&](const std::set<std::pair<std::string, std::string>>& side) {
    std::set<std::string> out;
    for (const auto& [name, hash] : side)
      out.insert(hashes[name].size() > 1 && !hash.empty() ? name + "#" + hash.substr(0, 6) : name);
    return json(std::vector<std::string>(out.begin(), out.end()));
  };
  return {names(a), names(b)};
}

struct Side {
  std::map<CellKey, size_t> ok;  // key -> index into runs
  json unmatched = json::array();
};

// Indexes one side's "ok" runs by (suite, setting, seed); two of one key is an error, since which to pair is unknown.
Side index_side(const LoadedRuns& runs, const char* side) {
  Side s;
  for (size_t i = 0; i < runs.runs.size(); ++i) {
    const json& spec = runs.runs[i]["spec"];
    const CellKey key{spec["suite"].get<std::string>(), spec["setting"].get<std::string>(),
                      spec["seed"].get<uint64_t>()};
    if (runs.runs[i]["status"] != "ok") {
      s.unmatched.push_back(
          {{"side", side}, {"path", runs.paths[i]}, {"reason", "status " + runs.runs[i]["status"].get<std::string>()}});
      continue;
    }
    const auto [it, inserted] = s.ok.emplace(key, i);
    if (!inserted)
      throw InputError(std::string("compare: the ") + side + " holds two runs of " + describe(key) + " ('" +
                       runs.paths[it->second] + "', " + label(runs.runs[it->second]["spec"]) + ", and '" +
                       runs.paths[i] + "', " + label(spec) +
                       "); pass files or folders that hold one configuration each");
  }
  return s;
}

// One seed's paired episodes of a split and condition: +1 where only the candidate succeeds, -1 where only the
// baseline does, 0 where both or neither do.
struct SeedPairs {
  uint64_t seed = 0;
  double baseline = 0, candidate = 0;  // success rates
  std::vector<int8_t> diffs;
  int won = 0, lost = 0;
};

}  // namespace

json compare_runs(const LoadedRuns& baseline, const LoadedRuns& candidate, const BootstrapDef& bootstrap) {
  const Side a = index_side(baseline, "baseline");
  const Side b = index_side(candidate, "candidate");
  json unmatched = a.unmatched;
  for (const json& u : b.unmatched) unmatched.push_back(u);
  for (const auto& [key, i] : a.ok)
    if (!b.ok.count(key))
      unmatched.push_back({{"side", "baseline"}, {"path", baseline.paths[i]}, {"reason", "no candidate run"}});
  for (const auto& [key, i] : b.ok)
    if (!a.ok.count(key))
      unmatched.push_back({{"side", "candidate"}, {"path", candidate.paths[i]}, {"reason", "no baseline run"}});

  // (suite, setting) -> split -> condition -> per-seed pairs
  std::map<std::pair<std::string, std::string>, std::map<std::string, std::map<std::string, std::vector<SeedPairs>>>>
      groups;
  std::set<std::pair<std::string, std::string>> learners_a, learners_b;  // (name, config hash)
  int pairs = 0;
  for (const auto& entry : a.ok) {
    const auto& key = entry.first;  // not a structured binding: C++17 lambdas (where, below) cannot capture one
    const size_t ia = entry.second;
    const auto found = b.ok.find(key);
    if (found == b.ok.end()) continue;
    const size_t ib = found->second;
    const json& ra = baseline.runs[ia];
    const json& rb = candidate.runs[ib];
    for (const auto& [run, set] : {std::pair{&ra, &learners_a}, {&rb, &learners_b}})
      set->emplace((*run)["spec"]["learner"].get<std::string>(), (*run)["spec"].value("learner_config_hash", ""));
    const auto where = [&](const std::string& what) {
      return "compare: " + describe(key) + " ('" + baseline.paths[ia] + "' and '" + candidate.paths[ib] + "'): " + what;
    };
    if (!ra.contains("episodes") || !rb.contains("episodes"))
      throw InputError(where("a run file has no episode table"));
    const std::vector<EpisodeRecord> ea = episodes_from_json(ra["episodes"]);
    const std::vector<EpisodeRecord> eb = episodes_from_json(rb["episodes"]);
    // The same episodes, by their seeds: a different dataset or protocol would pair unrelated episodes.
    std::map<std::pair<std::string, uint64_t>, const EpisodeRecord*> by_seed;
    for (const EpisodeRecord& e : eb) by_seed[{e.split, e.seed}] = &e;
    if (ea.size() != eb.size() || by_seed.size() != eb.size())
      throw InputError(where("they did not play the same episodes (" + std::to_string(ea.size()) + " and " +
                             std::to_string(eb.size()) + "); compare needs runs on the same dataset and protocol"));
    std::map<std::string, std::map<std::string, SeedPairs>> by_split;
    std::vector<std::pair<const EpisodeRecord*, int8_t>> twins;  // baseline episode, candidate - baseline success
    bool same_conditions = true;
    for (const EpisodeRecord& e : ea) {
      const auto m = by_seed.find({e.split, e.seed});
      if (m == by_seed.end() || m->second->demo != e.demo || m->second->episode != e.episode)
        throw InputError(where("episode " + std::to_string(e.episode) + " of demo " + std::to_string(e.demo) + " (" +
                               e.split + ") has no twin; compare needs runs on the same dataset and protocol"));
      const EpisodeRecord& f = *m->second;
      const int8_t d = static_cast<int8_t>(int(f.success) - int(e.success));
      twins.push_back({&e, d});
      same_conditions &= (f.disturbances > 0) == (e.disturbances > 0);
    }
    // VPAM places its obstacles at reset from the episode seed, so twins share their condition; a MuJoCo disturbance
    // can depend on what the agent did (a drop after a lift), and then the conditions are not paired: only "all".
    for (const auto& [e, d] : twins)
      for (const char* cond : {"all", e->disturbances > 0 ? "disturbed" : "undisturbed"}) {
        if (!same_conditions && std::string(cond) != "all") continue;
        SeedPairs& p = by_split[e->split][cond];
        p.seed = std::get<2>(key);
        p.baseline += e->success;
        p.candidate += e->success + d;
        p.diffs.push_back(d);
        p.won += d > 0;
        p.lost += d < 0;
      }
    for (auto& [split, conds] : by_split)
      for (auto& [cond, p] : conds) {
        p.baseline /= static_cast<double>(p.diffs.size());
        p.candidate /= static_cast<double>(p.diffs.size());
        groups[{std::get<0>(key), std::get<1>(key)}][split][cond].push_back(std::move(p));
      }
    ++pairs;
  }
  if (pairs == 0)
    throw InputError("compare: no (suite, setting, seed) has a run on both sides (" + std::to_string(a.ok.size()) +
                     " baseline, " + std::to_string(b.ok.size()) + " candidate runs with status ok)");

  json entries = json::array();
  Rng rng(bootstrap.seed);
  for (const auto& [cell, splits] : groups)
    for (const std::string& split : osil::split_names()) {
      if (!splits.count(split)) continue;
      for (const char* cond : {"all", "disturbed", "undisturbed"}) {
        if (!splits.at(split).count(cond)) continue;
        const std::vector<SeedPairs>& seeds = splits.at(split).at(cond);
        std::vector<double> base, cand, diff;
        json per_seed = json::array();
        int episodes = 0, won = 0, lost = 0;
        for (const SeedPairs& p : seeds) {
          base.push_back(p.baseline);
          cand.push_back(p.candidate);
          diff.push_back(p.candidate - p.baseline);
          episodes += static_cast<int>(p.diffs.size());
          won += p.won;
          lost += p.lost;
          per_seed.push_back({{"seed", p.seed},
                              {"baseline", p.baseline},
                              {"candidate", p.candidate},
                              {"difference", p.candidate - p.baseline},
                              {"episodes", p.diffs.size()},
                              {"won", p.won},
                              {"lost", p.lost}});
        }
        // Two-level bootstrap of the mean difference: seeds with replacement, then each drawn seed's episode pairs.
        Interval ci{mean(diff), mean(diff), mean(diff)};
        if (bootstrap.reps > 0) {
          std::vector<double> stats(static_cast<size_t>(bootstrap.reps));
          for (double& st : stats) {
            double total = 0;
            for (size_t k = 0; k < seeds.size(); ++k) {
              const std::vector<int8_t>& d = seeds[rng.index(seeds.size())].diffs;
              long sum = 0;
              for (size_t j = 0; j < d.size(); ++j) sum += d[rng.index(d.size())];
              total += static_cast<double>(sum) / static_cast<double>(d.size());
            }
            st = total / static_cast<double>(seeds.size());
          }
          const double tail = (1.0 - bootstrap.confidence) / 2.0 * 100.0;
          ci.low = percentile(stats, tail);
          ci.high = percentile(stats, 100.0 - tail);
        }
        int better = 0;
        for (double d : diff) better += d > 0;
        entries.push_back(
            {{"suite", cell.first},
             {"setting", cell.second},
             {"split", split},
             {"condition", cond},
             {"n_seeds", seeds.size()},
             {"episodes", episodes},
             {"baseline", mean(base)},
             {"candidate", mean(cand)},
             {"difference",
              {{"mean", mean(diff)}, {"se", standard_error(diff)}, {"ci_low", ci.low}, {"ci_high", ci.high}}},
             {"seeds_better", better},
             {"won", won},
             {"lost", lost},
             {"per_seed", per_seed}});
      }
    }
  const auto [labels_a, labels_b] = side_labels(learners_a, learners_b);
  return {{"schema_version", kComparisonSchemaVersion},
          {"kind", "osil-bench-comparison"},
          {"baseline", {{"runs", baseline.paths}, {"learners", labels_a}}},
          {"candidate", {{"runs", candidate.paths}, {"learners", labels_b}}},
          {"pairs", pairs},
          {"bootstrap",
           {{"statistic", "mean over seeds of the per-seed success difference (candidate - baseline)"},
            {"method", "percentile; seeds resampled with replacement, then each drawn seed's episode pairs"},
            {"reps", bootstrap.reps},
            {"confidence", bootstrap.confidence},
            {"seed", bootstrap.seed}}},
          {"entries", entries},
          {"unmatched", unmatched}};
}

std::string format_comparison(const json& c, const std::string& format) {
  if (format == "json") return c.dump(1) + "\n";
  if (format != "text" && format != "md")
    throw InputError("unknown format '" + format + "'; expected one of: text, md, json");
  const bool md = format == "md";
  std::vector<std::vector<std::string>> t = {{"suite", "setting", "split", "condition", "seeds", "baseline",
                                              "candidate", "difference", "CI", "per seed", "won / lost"}};
  for (const json& e : c["entries"]) {
    const json& d = e["difference"];
    std::string per_seed;
    for (const json& p : e["per_seed"]) per_seed += (per_seed.empty() ? "" : " ") + fixed(p["difference"], 2, true);
    t.push_back({e["suite"], e["setting"], e["split"], e["condition"], std::to_string(e["n_seeds"].get<int>()),
                 fixed(e["baseline"], 3), fixed(e["candidate"], 3),
                 fixed(d["mean"], 3, true) + (e["n_seeds"].get<int>() > 1 ? " ± " + fixed(d["se"], 3) : " (1 seed)"),
                 "[" + fixed(d["ci_low"], 3, true) + ", " + fixed(d["ci_high"], 3, true) + "]", per_seed,
                 std::to_string(e["won"].get<int>()) + " / " + std::to_string(e["lost"].get<int>()) + " of " +
                     std::to_string(e["episodes"].get<int>())});
  }
  std::ostringstream out;
  const auto join_names = [](const json& a) {
    std::string s;
    for (const json& x : a) s += (s.empty() ? "" : ", ") + x.get<std::string>();
    return s;
  };
  out << "Candidate (" << join_names(c["candidate"]["learners"]) << ") minus baseline ("
      << join_names(c["baseline"]["learners"]) << "), success rate on the same episodes, " << c["pairs"].get<int>()
      << " paired runs.\ndifference: mean over seeds ± paired standard error (none for one seed); CI: "
      << fixed(c["bootstrap"]["confidence"].get<double>() * 100, 0) << "% two-level bootstrap (seeds, then episodes; "
      << c["bootstrap"]["reps"].get<int>()
      << " reps); won / lost: episodes only the candidate / only the baseline succeeds in.\n\n";
  out << format_table(t, md);
  if (!c["unmatched"].empty()) {
    out << "\nNot compared: " << c["unmatched"].size() << "\n";
    for (const json& u : c["unmatched"])
      out << "  " << u["side"].get<std::string>() << " " << u["path"].get<std::string>() << ": "
          << u["reason"].get<std::string>() << "\n";
  }
  return out.str();
}

}  // namespace osil::metrics
