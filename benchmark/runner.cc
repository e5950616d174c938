// SPDX-License-Identifier: MIT
#include "benchmark/runner.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <map>

#include "benchmark/claim.h"
#include "benchmark/provenance.h"
#include "metrics/leaderboard.h"
#include "suites/core/error.h"
#include "suites/core/io.h"
#include "suites/core/rng.h"
#include "suites/core/rollout.h"

namespace osil {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A one-line progress bar on stderr, redrawn at most 10 times a second.
class ProgressBar : public ProgressSink {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled && ::isatty(2)) {}
  void set_total(double units) { total_ = units; }
  void set_label(std::string label) { label_ = std::move(label); }
  void advance(double units) {
    done_ += units;
    draw(false);
  }
  void training(double fraction, const std::string& note) override {
    train_note_ = note;
    train_fraction_ = fraction;
    draw(false);
  }
  void finish() {
    if (enabled_ && drawn_) std::fprintf(stderr, "\r\033[K");
  }

 private:
  void draw(bool force) {
    if (!enabled_) return;
    const auto now = Clock::now();
    if (!force && drawn_ && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    drawn_ = true;
    const double frac = total_ > 0 ? std::min(1.0, done_ / total_) : 0.0;
    const double elapsed = seconds_since(start_);
    const double eta = frac > 1e-6 ? elapsed * (1 - frac) / frac : 0.0;
    const int width = 24, filled = static_cast<int>(frac * width);
    std::string bar(static_cast<size_t>(filled), '=');
    bar += std::string(static_cast<size_t>(width - filled), ' ');
    std::fprintf(
        stderr, "\r\033[K[%s] %3.0f%% ETA %d:%02d  %s%s", bar.c_str(), frac * 100, static_cast<int>(eta) / 60,
        static_cast<int>(eta) % 60, label_.c_str(),
        train_note_.empty()
            ? ""
            : ("  train " + std::to_string(static_cast<int>(train_fraction_ * 100)) + "% " + train_note_).c_str());
    std::fflush(stderr);
  }

  bool enabled_;
  bool drawn_ = false;
  double total_ = 0, done_ = 0, train_fraction_ = 0;
  std::string label_, train_note_;
  Clock::time_point start_ = Clock::now(), last_;
};

struct PreparedSetting {
  std::string setting;
  Dataset dataset;
  std::string checksum;
  std::string source;  // "generated" or the file
};

}  // namespace

int episodes_per_demo(int n_demos, int min_episodes) {
  if (n_demos <= 0) return 0;
  return std::max(1, (min_episodes + n_demos - 1) / n_demos);
}

std::string cell_id(const CellIdentity& c) {
  json id = {{"suite", c.suite},
             {"setting", c.setting},
             {"setting_config", c.setting_config},
             {"learner", c.learner},
             {"learner_config", c.learner_config},
             {"seed", c.seed},
             {"budget", c.budget},
             {"protocol", c.protocol},
             {"splits", c.splits},
             {"dataset", c.dataset},
             {"code", c.code}};
  if (!c.variant.empty()) id["variant"] = c.variant;  // no field without one: older cell ids stay valid
  return hex64(fnv1a64(c.model_dir.empty() ? id.dump() : id.dump() + "model:" + c.model_dir));
}

uint64_t episode_seed(int run_seed, const std::string& setting, const std::string& split, int demo, int episode) {
  return derive_seed(static_cast<uint64_t>(run_seed), "episode/" + setting + "/" + split, static_cast<uint64_t>(demo),
                     static_cast<uint64_t>(episode));
}

std::string setting_path(const std::string& setting) {
  std::string out = setting;
  for (char& c : out)
    if (c == ':' || c == ',' || c == ' ' || c == '\\') c = '+';
  return out;
}

std::vector<std::pair<std::string, std::string>> parse_learner_options(const std::vector<std::string>& flags) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& kv : flags) {
    const size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("--learner-option '" + kv + "' must be key=value");
    out.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
  }
  return out;
}

std::vector<std::string> parse_splits(const std::string& spec) {
  std::vector<std::string> out;
  if (spec == "all") return split_names();
  for (const std::string& s : split_names())
    if ((spec == "val" && !is_test_split(s)) || (spec == "test" && is_test_split(s))) out.push_back(s);
  if (!out.empty()) return out;
  std::vector<std::string> asked;
  for (size_t start = 0; start <= spec.size();) {
    const size_t comma = std::min(spec.find(',', start), spec.size());
    asked.push_back(spec.substr(start, comma - start));
    start = comma + 1;
  }
  for (const std::string& a : asked) {
    bool known = false;
    for (const std::string& s : split_names()) known |= s == a;
    if (!known)
      throw InputError("--splits '" + spec + "': unknown split '" + a +
                       "'; expected val, test, all or a list of: " + join(split_names()));
  }
  for (const std::string& s : split_names())
    for (const std::string& a : asked)
      if (a == s) {
        out.push_back(s);
        break;
      }
  return out;
}

std::vector<metrics::EpisodeRecord> evaluate(const Suite& suite, const std::string& setting, const Dataset& dataset,
                                             const Learner& learner, int run_seed, const Budget& budget,
                                             const std::function<void()>& on_episode, long* env_steps,
                                             const std::vector<std::string>& splits) {
  std::unique_ptr<Env> env = suite.make_env(setting, dataset);
  std::vector<metrics::EpisodeRecord> records;
  for (const std::string& split : splits.empty() ? split_names() : splits) {
    const std::vector<const Demo*> demos = dataset.split(split);
    const int per_demo = episodes_per_demo(static_cast<int>(demos.size()), budget.min_episodes_per_split);
    for (const Demo* demo : demos) {
      std::unique_ptr<Imitator> imitator = learner.imitator(*demo);
      for (int e = 0; e < per_demo; ++e) {
        EpisodeSpec spec;
        spec.demo = demo;
        spec.start_step = 0;
        spec.seed = episode_seed(run_seed, setting, split, demo->id, e);
        imitator->reset();
        const EpisodeOutcome out =
            run_episode(*env, spec, [&](const float* obs, float* action) { imitator->act(obs, action); });
        metrics::EpisodeRecord rec;
        rec.split = split;
        rec.demo = demo->id;
        rec.episode = e;
        rec.seed = spec.seed;
        rec.world = demo->variant.world;
        // VPAM places its obstacles at reset; the MuJoCo disturbances happen during the episode (a drop, a push):
        // an episode is disturbed when either happened.
        rec.disturbances = std::max(out.disturbances_at_reset, out.disturbances);
        rec.steps = out.steps;
        rec.ret = out.ret;
        rec.success = out.success;
        rec.death = out.death;
        rec.unstable = out.unstable;
        rec.timeout = out.timeout;
        if (env_steps) *env_steps += rec.steps;
        records.push_back(rec);
        if (on_episode) on_episode();
      }
    }
  }
  return records;
}

void validate_variant(const std::string& variant) {
  const bool ok =
      variant.size() <= 64 && std::all_of(variant.begin(), variant.end(), [](char ch) {
        return std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '_' || ch == '-' || ch == '=';
      });
  if (!ok || variant == "." || variant == "..")
    throw InputError("--variant '" + variant +
                     "' must be at most 64 letters, digits, '.', '_', '-' or '=' (it names a folder)");
}

std::unique_ptr<Learner> configured_learner(const std::string& name, const Suite& suite, const Budget& budget,
                                            const std::vector<std::pair<std::string, std::string>>& options) {
  std::unique_ptr<Learner> learner = LearnerRegistry::instance().create(name);
  learner->set_domain(suite.domain());
  learner->set_budget(budget);
  learner->set_options(options);
  return learner;
}

std::vector<Cell> plan(const RunRequest& req) {
  validate_variant(req.variant);
  std::unique_ptr<Suite> suite = SuiteRegistry::instance().create(req.suite);
  const Budget budget = parse_budget(req.budget);
  std::unique_ptr<Learner> learner = configured_learner(req.learner, *suite, budget, req.learner_options);
  std::vector<std::string> settings = req.settings;
  if (settings.empty())
    for (const SettingInfo& s : suite->settings()) settings.push_back(s.name);
  if (req.seeds < 1 || req.seeds > 1000)
    throw InputError("--seeds must be in 1..1000 (got " + std::to_string(req.seeds) + ")");
  const std::vector<std::string> splits = parse_splits(req.splits);
  std::vector<Cell> cells;
  for (const std::string& setting : settings) {
    const json setting_config = suite->setting_config(setting);  // validates the setting
    for (int seed = req.first_seed; seed < req.first_seed + req.seeds; ++seed) {
      Cell c;
      c.suite = req.suite;
      c.setting = setting;
      c.learner = req.learner;
      c.variant = req.variant;
      c.seed = seed;
      c.path =
          (std::filesystem::path(req.out_dir) / req.suite / setting_path(setting) /
           metrics::learner_label(req.learner, req.variant, req.budget) / ("seed_" + std::to_string(seed) + ".json"))
              .string();
      c.cell_id =
          cell_id({c.suite, setting, setting_config, c.learner, learner->config(), seed, budget.to_json(),
                   kProtocolVersion, splits, req.dataset_path.empty() ? json(req.dataset_seed) : json(req.dataset_path),
                   git_commit(), req.variant, req.model_dir});
      c.learner_config_hash = hex64(fnv1a64(learner->config().dump()));
      c.splits = splits;
      cells.push_back(c);
    }
  }
  return cells;
}

int run(const RunRequest& req, std::string* table_out) {
  if (req.shard_count < 1 || req.shard_index < 0 || req.shard_index >= req.shard_count)
    throw InputError("--shard must be i/n with 0 <= i < n");
  if (!req.dataset_path.empty() && req.settings.size() != 1)
    throw InputError("--dataset needs exactly one --setting (a dataset belongs to one setting)");
  const Budget budget = parse_budget(req.budget);
  std::unique_ptr<Suite> suite = SuiteRegistry::instance().create(req.suite);
  const std::vector<Cell> all_cells = plan(req);
  const std::vector<std::string> scored = parse_splits(req.splits);
  if (!req.model_dir.empty()) {
    if (all_cells.size() != 1)
      throw InputError("--model evaluates one trained model: give one --setting and --seeds 1 (the plan has " +
                       std::to_string(all_cells.size()) + " cells)");
    if (!std::filesystem::is_directory(req.model_dir))
      throw InputError("--model '" + req.model_dir + "' is not a folder");
  }

  // Load or validate the given dataset before anything is written.
  std::map<std::string, PreparedSetting> prepared;
  if (!req.dataset_path.empty()) {
    PreparedSetting p;
    p.setting = req.settings[0];
    p.dataset = load_dataset(req.dataset_path);
    suite->validate_dataset(p.dataset, p.setting);
    p.checksum = dataset_checksum([&] {
      json j = dataset_to_json(p.dataset);
      j.erase("checksum");
      return j;
    }());
    p.source = req.dataset_path;
    prepared[p.setting] = std::move(p);
  }

  make_dirs(req.out_dir);
  json plan_json = {{"kind", "osil-bench-plan"}, {"protocol_version", kProtocolVersion}, {"cells", json::array()}};
  for (const Cell& c : all_cells)
    plan_json["cells"].push_back({{"suite", c.suite},
                                  {"setting", c.setting},
                                  {"learner", c.learner},
                                  {"variant", c.variant},
                                  {"budget", req.budget},  // part of the run's label (learner@smoke)
                                  {"seed", c.seed},
                                  {"learner_config_hash", c.learner_config_hash},
                                  {"splits", c.splits},
                                  {"cell_id", c.cell_id},
                                  {"path", c.path}});
  if (req.write_summaries)
    write_json_file(
        (std::filesystem::path(req.out_dir) / "plans" /
         (req.suite + "-" + metrics::learner_label(req.learner, req.variant) + "-" + req.budget + ".plan.json"))
            .string(),
        plan_json);

  std::vector<Cell> cells;
  for (size_t i = 0; i < all_cells.size(); ++i)
    if (static_cast<int>(i % static_cast<size_t>(req.shard_count)) == req.shard_index) cells.push_back(all_cells[i]);
  // More shards than cells (--jobs 2 with one seed): this one has nothing to run and no table to add; the shards
  // with cells (or --jobs' parent) write the leaderboard. Building one here could find no run file yet and fail.
  if (cells.empty()) {
    if (table_out) table_out->clear();
    return 0;
  }

  // Skip cells whose run file exists with the same cell id.
  const auto finished = [&](const Cell& c) {
    if (req.force || !std::filesystem::exists(c.path)) return false;
    try {
      const json r = read_json_file(c.path);
      return string_field(r, "cell_id") == c.cell_id && string_field(r, "status") == "ok";
    } catch (const InputError&) {
      return false;  // unreadable: run it again (the write is atomic, so this is a foreign file)
    }
  };
  std::vector<Cell> todo;
  for (const Cell& c : cells)
    if (!finished(c)) todo.push_back(c);

  ProgressBar bar(req.progress);
  double total_units = 0;
  const auto prepare = [&](const std::string& setting) -> PreparedSetting& {
    auto it = prepared.find(setting);
    if (it != prepared.end()) return it->second;
    PreparedSetting p;
    p.setting = setting;
    bar.set_label("generating dataset " + setting);
    p.dataset = suite->generate_dataset(setting, req.dataset_seed, budget.dataset_scale);
    json j = dataset_to_json(p.dataset);
    p.checksum = j["checksum"];
    p.source = "generated";
    return prepared[setting] = std::move(p);
  };
  // Progress units: one per evaluation episode, plus a training share for trainable learners.
  std::map<std::string, double> cell_units;
  for (const Cell& c : todo) {
    const Dataset& d = prepare(c.setting).dataset;
    double units = 0;
    for (const std::string& split : scored) {
      const int n = static_cast<int>(d.split(split).size());
      units += n * episodes_per_demo(n, budget.min_episodes_per_split);
    }
    cell_units[c.cell_id] = units;
    total_units += units;
  }
  bar.set_total(total_units);

  int failures = 0;
  int index = 0, held_elsewhere = 0, finished_elsewhere = 0;
  for (const Cell& c : todo) {
    ++index;
    // Another process on this output folder may be running the cell: leave it to that one.
    ClaimGuard claim;
    if (req.claim_cells) {
      ClaimHolder holder;
      if (!try_claim(c, &holder)) {
        bar.advance(cell_units[c.cell_id]);
        std::fprintf(stderr, "\nosil-bench: cell %s seed %d is being run by %s:%ld; skipped\n", c.setting.c_str(),
                     c.seed, holder.host.c_str(), holder.pid);
        ++held_elsewhere;
        continue;
      }
      claim.path = claim_path(c);
      if (finished(c)) {  // that process finished it between our check and our claim
        bar.advance(cell_units[c.cell_id]);
        ++finished_elsewhere;
        continue;
      }
    }
    PreparedSetting& p = prepare(c.setting);
    bar.set_label("cell " + std::to_string(index) + "/" + std::to_string(todo.size()) + " " + c.setting + " " +
                  metrics::learner_label(c.learner, c.variant, req.budget) + " seed " + std::to_string(c.seed));
    const auto t0 = Clock::now();
    json run_json;
    run_json["schema_version"] = metrics::kRunSchemaVersion;
    run_json["kind"] = "osil-bench-run";
    run_json["cell_id"] = c.cell_id;
    std::unique_ptr<Learner> learner = configured_learner(c.learner, *suite, budget, req.learner_options);
    run_json["spec"] = {{"suite", c.suite},
                        {"setting", c.setting},
                        {"setting_config", suite->setting_config(c.setting)},
                        {"learner", c.learner},
                        {"learner_config", learner->config()},
                        {"learner_config_hash", hex64(fnv1a64(learner->config().dump()))},
                        {"plan_config_hash", c.learner_config_hash},
                        {"seed", c.seed},
                        {"budget", budget.to_json()},
                        {"splits", scored}};
    if (!c.variant.empty()) run_json["spec"]["variant"] = c.variant;
    run_json["dataset"] = {{"source", p.source},     {"seed", p.dataset.seed},     {"scale", p.dataset.scale},
                           {"checksum", p.checksum}, {"expert", p.dataset.expert}, {"demos", p.dataset.demos.size()}};
    for (const auto& [name, ids] : p.dataset.splits) run_json["dataset"]["splits"][name] = ids.size();
    long env_steps = 0;
    double train_s = 0, eval_s = 0;
    try {
      std::unique_ptr<Env> probe = suite->make_env(c.setting, p.dataset);
      learner->setup({probe->observation_space(), probe->action_space(), probe->horizon()});
      // What the model is trained with, as used: setup may resolve options from the spaces (DDT's position prior).
      run_json["spec"]["learner_config"] = learner->config();
      run_json["spec"]["learner_config_hash"] = hex64(fnv1a64(learner->config().dump()));
      // The learner's view: copies of the training and val demos. The test demos stay here.
      std::deque<Demo> training_demos;
      const auto copies = [&](const std::string& split) {
        std::vector<const Demo*> out;
        for (const Demo* d : p.dataset.split(split)) out.push_back(&training_demos.emplace_back(*d));
        return out;
      };
      TrainContext ctx;
      ctx.setting = c.setting;
      ctx.seen = copies("seen");
      ctx.val_demo = copies("val_demo");
      ctx.val_map = copies("val_map");
      ctx.make_env = [&suite, &c, &p] { return suite->make_env(c.setting, p.dataset); };
      ctx.budget = budget;
      ctx.seed = derive_seed(static_cast<uint64_t>(c.seed), "train/" + c.learner);
      ctx.progress = &bar;
      const std::string stem = c.path.substr(0, c.path.size() - 5);  // <run>/seed_<k>
      ctx.checkpoint_dir = stem + ".ckpt";
      const auto tt = Clock::now();
      if (req.model_dir.empty()) {
        learner->train(ctx);
        learner->save(stem + ".model");  // parameter-free learners write nothing
        // A finished training's learning curve beside its run file; the checkpoint's copy is the live one, which a
        // rerun or a resume rewrites (and results/ does not keep).
        const std::string live_curve = ctx.checkpoint_dir + ".curve.jsonl";
        if (std::filesystem::exists(live_curve)) write_file_atomic(stem + ".curve.jsonl", read_file(live_curve));
      } else {
        learner->load(req.model_dir);  // evaluation only
        // The model was trained with its own configuration, not the command line's: that one is the run's
        // learner_config; what this run chose for evaluation (its options, its resolved config) sits beside it.
        json model = {{"path", req.model_dir}};
        run_json["spec"]["evaluation"] = {{"learner_options", json::array()}, {"learner_config", learner->config()}};
        for (const auto& [k, v] : req.learner_options)
          run_json["spec"]["evaluation"]["learner_options"].push_back(k + "=" + v);
        for (const char* f : {"config.json", "state.json"}) {
          const std::filesystem::path cfg = std::filesystem::path(req.model_dir) / f;
          if (std::filesystem::exists(cfg)) {
            const json saved = read_json_file(cfg.string());
            const json trained = saved.contains("config") ? saved["config"] : saved;  // a checkpoint nests it
            run_json["spec"]["learner_config"] = trained;
            run_json["spec"]["learner_config_hash"] = hex64(fnv1a64(trained.dump()));
            if (saved.contains("env_steps")) model["env_steps"] = saved["env_steps"];
            if (saved.contains("updates")) model["updates"] = saved["updates"];
            break;
          }
        }
        run_json["spec"]["model"] = model;
      }
      train_s = seconds_since(tt);
      const auto te = Clock::now();
      const std::vector<metrics::EpisodeRecord> episodes = evaluate(
          *suite, c.setting, p.dataset, *learner, c.seed, budget, [&] { bar.advance(1); }, &env_steps, scored);
      eval_s = seconds_since(te);
      json per_demo = json::object();
      for (const std::string& split : scored) {
        const int n = static_cast<int>(p.dataset.split(split).size());
        if (n > 0) per_demo[split] = episodes_per_demo(n, budget.min_episodes_per_split);
      }
      json splits_scored = json::object();
      for (const std::string& split : scored)
        if (!p.dataset.split(split).empty()) splits_scored[split] = split_role(split);
      run_json["protocol"] = {{"version", kProtocolVersion},
                              {"splits_scored", splits_scored},
                              {"episodes_per_demo", per_demo},
                              {"min_episodes_per_split", budget.min_episodes_per_split},
                              {"start", "demo step 0 plus uniform noise"},
                              {"start_noise", suite->setting_config(c.setting).value("start_noise", 0.0)},
                              {"actions", learner->evaluation_actions()},
                              {"episode_seeds", "derive_seed(run seed, episode/<setting>/<split>, demo, episode)"},
                              {"horizon", probe->horizon()},
                              {"success_definition", suite->success_definition()}};
      run_json["metrics"] = metrics::summarize(episodes);
      run_json["episodes"] = metrics::episodes_to_json(episodes);
      run_json["status"] = "ok";
    } catch (const std::exception& e) {
      run_json["status"] = "failed";
      run_json["error"] = e.what();
      ++failures;
      bar.advance(cell_units[c.cell_id]);
      std::fprintf(stderr, "\nosil-bench: cell %s seed %d failed: %s\n", c.setting.c_str(), c.seed, e.what());
    }
    // env_steps and updates are training's (what the learner spent); evaluation's steps are counted apart.
    const json training = learner->training_summary();
    run_json["timing"] = {{"train_s", train_s},
                          {"eval_s", eval_s},
                          {"wall_s", seconds_since(t0)},
                          {"env_steps", training.value("env_steps", 0L)},
                          {"updates", training.value("updates", 0L)},
                          {"eval_env_steps", env_steps},
                          {"training", training}};
    run_json["provenance"] = provenance();
    // Indented for reading, except the episode table, which is one compact line (a third of the size).
    json episodes = run_json.contains("episodes") ? run_json["episodes"] : json();
    run_json.erase("episodes");
    std::string text = run_json.dump(1);
    if (!episodes.is_null()) text = text.substr(0, text.size() - 2) + ",\n \"episodes\": " + episodes.dump() + "\n}";
    write_file_atomic(c.path, text + "\n");
  }
  bar.finish();
  if (req.claim_cells)
    std::fprintf(stderr, "osil-bench: %zu cells: %zu run here, %zu already done, %d run by another process\n",
                 cells.size(), todo.size() - held_elsewhere - finished_elsewhere, cells.size() - todo.size(),
                 held_elsewhere + finished_elsewhere);

  if (!req.write_summaries || !req.write_leaderboard) {
    if (table_out) table_out->clear();
    return failures;
  }
  // The leaderboard covers every run file in out_dir (earlier invocations included).
  metrics::LoadedRuns loaded = metrics::load_runs({req.out_dir});
  const json lb = metrics::build_leaderboard(loaded, metrics::BootstrapDef{});
  write_json_file((std::filesystem::path(req.out_dir) / "leaderboard.json").string(), lb);
  if (table_out) *table_out = metrics::format_leaderboard(lb, "text");
  return failures;
}

}  // namespace osil
