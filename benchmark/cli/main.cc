// SPDX-License-Identifier: MIT
// osil-bench: the command line. Every user error is one line on stderr and exit code 2.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "benchmark/campaign.h"
#include "benchmark/learner.h"
#include "benchmark/render.h"
#include "benchmark/report.h"
#include "benchmark/runner.h"
#include "benchmark/verify.h"
#include "metrics/compare.h"
#include "metrics/curves.h"
#include "metrics/leaderboard.h"
#include "suites/core/error.h"
#include "suites/mujoco/mj_model.h"

namespace {

using namespace osil;

// "auto": the shard from the scheduler's environment (Slurm array tasks, Open MPI or PMI ranks).
std::string shard_from_environment() {
  const auto env = [](const char* k) { return std::getenv(k) ? std::string(std::getenv(k)) : std::string(); };
  if (!env("SLURM_ARRAY_TASK_ID").empty() && !env("SLURM_ARRAY_TASK_COUNT").empty()) {
    const int first = env("SLURM_ARRAY_TASK_MIN").empty() ? 0 : std::stoi(env("SLURM_ARRAY_TASK_MIN"));
    return std::to_string(std::stoi(env("SLURM_ARRAY_TASK_ID")) - first) + "/" + env("SLURM_ARRAY_TASK_COUNT");
  }
  if (!env("OMPI_COMM_WORLD_RANK").empty()) return env("OMPI_COMM_WORLD_RANK") + "/" + env("OMPI_COMM_WORLD_SIZE");
  if (!env("PMI_RANK").empty()) return env("PMI_RANK") + "/" + env("PMI_SIZE");
  throw InputError("--shard auto: no SLURM_ARRAY_TASK_ID/COUNT, OMPI_COMM_WORLD_RANK/SIZE or PMI_RANK/SIZE set");
}

void parse_shard(std::string s, RunRequest& req) {
  if (s.empty()) return;
  if (s == "auto") s = shard_from_environment();
  const size_t slash = s.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    size_t a = 0, b = 0;
    req.shard_index = std::stoi(s.substr(0, slash), &a);
    req.shard_count = std::stoi(s.substr(slash + 1), &b);
    if (a != slash || b != s.size() - slash - 1) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw InputError("--shard '" + s + "' must be i/n, e.g. 0/4");
  }
}

Dataset dataset_for(const Suite& suite, const std::string& setting, const std::string& path, uint64_t seed,
                    const std::string& budget) {
  if (!path.empty()) {
    Dataset d = load_dataset(path);
    suite.validate_dataset(d, setting);
    return d;
  }
  return suite.generate_dataset(setting, seed, parse_budget(budget).dataset_scale);
}

// --jobs N: N child processes of this binary, each running shard i/N of the plan with one thread, then one
// leaderboard over everything. Processes, not threads: two torch threads in one process ran several times slower
// on 2 vCPUs, two one-thread processes each kept full speed.
int run_jobs(int jobs, int argc, char** argv, const std::string& out_dir, bool quiet, bool shard_children) {
  std::vector<pid_t> children;
  for (int i = 0; i < jobs; ++i) {
    std::vector<std::string> args;
    for (int a = 0; a < argc; ++a) {
      const std::string s = argv[a];
      if (s == "--jobs" || s == "--shard") {
        ++a;
        continue;
      }
      if (s.rfind("--jobs=", 0) == 0 || s.rfind("--shard=", 0) == 0) continue;
      args.push_back(s);
    }
    if (shard_children) args.insert(args.end(), {"--shard", std::to_string(i) + "/" + std::to_string(jobs)});
    args.insert(args.end(), {"--quiet", "--no-progress", "--worker"});
    std::vector<char*> cargs;
    for (std::string& s : args) cargs.push_back(s.data());
    cargs.push_back(nullptr);
    // The worker's index, so that a scheduler task's workers are told apart in their claims (benchmark/claim.h).
    std::vector<std::string> env_strings;
    for (char** e = environ; *e; ++e)
      if (std::string(*e).rfind("OSIL_WORKER_INDEX=", 0) != 0) env_strings.emplace_back(*e);
    env_strings.push_back("OSIL_WORKER_INDEX=" + std::to_string(i));
    std::vector<char*> cenv;
    for (std::string& s : env_strings) cenv.push_back(s.data());
    cenv.push_back(nullptr);
    pid_t pid = 0;
    if (::posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, cargs.data(), cenv.data()) != 0)
      throw std::runtime_error("cannot start a worker process");
    children.push_back(pid);
  }
  int failed = 0;
  for (pid_t pid : children) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    failed += !(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  const metrics::LoadedRuns loaded = metrics::load_runs({out_dir});
  const json board = metrics::build_leaderboard(loaded, metrics::BootstrapDef{});
  write_json_file(out_dir + "/leaderboard.json", board);
  if (!quiet) std::cout << metrics::format_leaderboard(board, "text") << std::flush;
  std::fprintf(stderr, "osil-bench: %d worker(s) finished, %d failed; results in %s\n", jobs, failed, out_dir.c_str());
  return failed ? 1 : 0;
}

// list --options <learner>: the learner's options, from its own table.
int cmd_list_options(const std::string& learner_name) {
  const auto learner = LearnerRegistry::instance().create(learner_name);
  const std::vector<LearnerOption> options = learner->options();
  if (options.empty()) {
    std::cout << learner_name << " takes no --learner-option\n";
    return 0;
  }
  size_t width = 0;
  for (const LearnerOption& o : options) width = std::max(width, o.name.size());
  std::cout << learner_name << " options (--learner-option name=value):\n";
  for (const LearnerOption& o : options)
    std::cout << "  " << o.name << std::string(width - o.name.size() + 2, ' ') << o.values << "\n"
              << "  " << std::string(width + 2, ' ') << o.help << "\n";
  return 0;
}

int cmd_list() {
  std::cout << "Suites:\n";
  for (const std::string& name : SuiteRegistry::instance().names()) {
    auto suite = SuiteRegistry::instance().create(name);
    std::cout << "  " << name << "  " << suite->description() << "\n    settings:\n";
    for (const SettingInfo& s : suite->settings()) std::cout << "      " << s.name << "  " << s.description << "\n";
  }
  std::cout << "Learners:\n";
  for (const auto& e : LearnerRegistry::instance().entries())
    std::cout << "  " << e.name << "  " << e.description << "\n";
  std::cout << "Budgets: " << join(budget_names()) << "\n";
  // Where the data files come from: an installed prefix's share/osil_bench, or the source tree.
  std::cout << "MuJoCo models: " << mujoco::assets_dir() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"osil-bench: runtime one-shot imitation learning under unforeseen changes (DDT, ICML 2024)"};
  app.require_subcommand(1);
  std::vector<std::string> plugins;
  app.add_option("--plugin", plugins, "Load a learner plugin (shared library); repeatable");

  auto* list = app.add_subcommand("list", "List suites, their settings, and learners");
  std::string options_of;
  list->add_option("--options", options_of, "List one learner's options instead (e.g. ddt, dcrl)");

  std::string suite_name = "vpam", setting, out, dataset_path, budget = "quick", learner_name, shard, format = "text";
  uint64_t seed = 0;
  int seeds = 3, demo = 0, episode = 0, ray_step = 0;
  bool force = false, no_progress = false, quiet = false;

  auto* demos = app.add_subcommand("demos", "Generate a dataset with the suite's expert (JSON, or CBOR for .cbor)");
  demos->add_option("--suite", suite_name, "Suite")->capture_default_str();
  demos->add_option("--setting", setting, "Setting, e.g. single-map/obstacles/coords")->required();
  demos->add_option("--seed", seed, "Dataset seed")->capture_default_str();
  demos->add_option("--budget", budget, "smoke gives a small dataset for tests")->capture_default_str();
  demos->add_option("--out", out, "Output file (.json or .cbor)")->required();

  auto* experts =
      app.add_subcommand("experts",
                         "How often the suite's expert succeeds on its task's start distribution, with and without the "
                         "disturbance, per region (JSON)");
  experts->add_option("--suite", suite_name, "Suite")->capture_default_str();
  std::vector<std::string> expert_settings;
  experts->add_option("--setting", expert_settings, "Setting(s); default: every setting of the suite");
  int expert_variants = 300;
  experts->add_option("--variants", expert_variants, "Variants to try (a dataset's first draws)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  experts->add_option("--seed", seed, "Dataset seed whose variants are tried")->capture_default_str();

  auto* verify = app.add_subcommand(
      "verify",
      "Check run files against themselves: schema, metrics from the episode table, episode seeds, cell id, dataset "
      "checksum (exit 1 on any problem)");
  std::vector<std::string> verify_paths;
  verify->add_option("paths", verify_paths, "Run files or folders (searched for seed_<k>.json)")->required();
  std::string verify_schema;
  verify->add_option("--schema", verify_schema, "run.schema.json (default: the source tree's docs/schema/)");
  bool verify_no_datasets = false;
  verify->add_flag("--no-datasets", verify_no_datasets, "Skip regenerating the datasets (their checksums)");

  std::vector<std::string> settings;
  auto* run =
      app.add_subcommand("run", "Train and evaluate a learner on every split; write run files and a leaderboard");
  run->add_option("--suite", suite_name, "Suite")->capture_default_str();
  run->add_option("--setting", settings, "Setting(s); default: every setting of the suite");
  learner_name = "ddt";  // the flagship learner (issue 3)
  run->add_option("--learner", learner_name, "Learner")->capture_default_str();
  run->add_option("--seeds", seeds, "Number of seeds (0 .. N-1)")->capture_default_str()->check(CLI::Range(1, 1000));
  run->add_option("--budget", budget, "smoke, quick, standard or paper")->capture_default_str();
  int first_seed = 0;
  run->add_option("--first-seed", first_seed, "First run seed (seeds K .. K+N-1)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  run->add_option("--out", out, "Output folder (default out/<suite>-<learner>)");
  run->add_option("--dataset", dataset_path, "Use this dataset (from `demos`) instead of generating one");
  run->add_option("--dataset-seed", seed, "Seed of the generated dataset")->capture_default_str();
  run->add_option("--shard", shard, "Run only cells i, i+n, ... of the plan (i/n, or auto from Slurm/MPI)");
  run->add_flag("--force", force, "Rerun cells that already have a result");
  std::vector<std::string> learner_options;
  run->add_option("--learner-option", learner_options, "Learner hyper-parameter override key=value; repeatable");
  std::string variant;
  run->add_option("--variant", variant,
                  "Name what the learner options change (e.g. obstacles-bc): runs go to <learner>+<variant>/ and "
                  "form that leaderboard row");
  std::string run_model;
  run->add_option("--model", run_model,
                  "Evaluate this trained model folder (seed_<k>.model or a checkpoint seed_<k>.ckpt) instead of "
                  "training; one --setting, --seeds 1");
  std::string splits = "all";
  run->add_option("--splits", splits,
                  "Splits to score: val (seen + validation: for choosing a configuration), test (once it is fixed), "
                  "all, or a comma-separated list")
      ->capture_default_str();
  run->add_flag("--no-progress", no_progress, "No progress bar");
  run->add_flag("--quiet", quiet, "Do not print the table");
  std::string run_plan_path;
  bool dry_run = false;
  run->add_option("--plan", run_plan_path,
                  "Run the cells of this plan file (from `plan --write`) that have no finished run file yet; "
                  "workers claim cells, so any number of runs may share a plan");
  run->add_flag("--dry-run", dry_run, "With --plan: list the cells still to run and why, run none");
  std::vector<std::string> plan_rows;
  run->add_option("--plan-row", plan_rows,
                  "With --plan: run only the cells of this leaderboard row (e.g. ddt+disturbed-10); repeatable");
  std::vector<int> plan_seeds;
  run->add_option("--plan-seed", plan_seeds,
                  "With --plan: run only the cells of this seed (e.g. 0, every row's first seed); repeatable")
      ->check(CLI::NonNegativeNumber);
  bool worker = false;  // set by --jobs for its children: the parent writes the leaderboard once
  run->add_flag("--worker", worker, "")->group("");
  int jobs = 1;
  run->add_option("--jobs", jobs, "Worker processes, one thread each (cells are split between them)")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));

  auto* plan_cmd = app.add_subcommand("plan", "List the cells a run would execute (JSON lines: stable order and ids)");
  plan_cmd->add_option("--suite", suite_name, "Suite")->capture_default_str();
  plan_cmd->add_option("--setting", settings, "Setting(s); default: every setting of the suite");
  plan_cmd->add_option("--learner", learner_name, "Learner")->capture_default_str();
  plan_cmd->add_option("--seeds", seeds, "Number of seeds")->capture_default_str()->check(CLI::Range(1, 1000));
  plan_cmd->add_option("--budget", budget, "Budget")->capture_default_str();
  plan_cmd->add_option("--out", out, "Output folder the run would use");
  plan_cmd->add_option("--splits", splits, "Splits the run would score (as run's --splits)")->capture_default_str();
  plan_cmd->add_option("--learner-option", learner_options, "Learner hyper-parameter override key=value; repeatable");
  plan_cmd->add_option("--variant", variant, "Variant name (as run's --variant)");
  plan_cmd->add_option("--first-seed", first_seed, "First run seed")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  std::string plan_write, plan_description;
  plan_cmd->add_option("--write", plan_write,
                       "Add these cells to this plan file (created when missing; a cell with the same run file is "
                       "replaced) instead of printing them");
  plan_cmd->add_option("--description", plan_description, "With --write: what the plan is for");

  std::vector<std::string> inputs;
  auto* lb = app.add_subcommand("leaderboard", "Merge run files into a table (mean ± s.e. and IQM with bootstrap CI)");
  lb->add_option("inputs", inputs, "Run files or folders")->required();
  lb->add_option("--format", format, "text, md, json or html (one self-contained page with the figures inline)")
      ->capture_default_str();
  std::string figures_dir;
  lb->add_option("--figures", figures_dir,
                 "Also draw the figures (VPAM: success with and without obstacles per map and coords; learning "
                 "curves on val per setting) as SVG files into this folder");
  int reps = 50000;
  uint64_t bootstrap_seed = 0;
  lb->add_option("--reps", reps, "Bootstrap repetitions")->capture_default_str()->check(CLI::Range(0, 10000000));
  lb->add_option("--bootstrap-seed", bootstrap_seed, "Bootstrap seed")->capture_default_str();

  std::string compare_baseline, compare_candidate;
  auto* compare = app.add_subcommand(
      "compare", "Paired comparison of two sets of runs on the same episodes: candidate minus baseline, per seed");
  compare->add_option("baseline", compare_baseline, "Run file or folder: the baseline")->required();
  compare->add_option("candidate", compare_candidate, "Run file or folder: the candidate")->required();
  compare->add_option("--format", format, "text, md or json")->capture_default_str();
  compare->add_option("--reps", reps, "Bootstrap repetitions")->capture_default_str()->check(CLI::Range(0, 10000000));
  compare->add_option("--bootstrap-seed", bootstrap_seed, "Bootstrap seed")->capture_default_str();

  std::vector<std::string> curve_inputs;
  metrics::CurveDef curve_def;
  std::string curve_metrics = "seen_success,val_success", curves_out;
  auto* curves = app.add_subcommand(
      "curves", "Learning curves of trained runs (held-out success while training), per configuration over seeds");
  curves->add_option("inputs", curve_inputs, "Run folders or .curve.jsonl files, each optionally LABEL=PATH")
      ->required();
  curves->add_option("--x", curve_def.x, "x axis: env_steps or updates")->capture_default_str();
  curves->add_option("--metric", curve_metrics, "Comma-separated curve keys")->capture_default_str();
  curves->add_option("--grid", curve_def.grid, "Points of the common grid")->capture_default_str();
  curves->add_option("--smooth", curve_def.smooth, "Trailing moving average over this many logged points")
      ->capture_default_str();
  curves->add_flag("--shared-range", curve_def.shared_range,
                   "One x range for every configuration (what all their runs cover), so the table's columns align");
  curves->add_option("--out", curves_out, "Also draw the curves into this .svg or .png");
  curves->add_option("--format", format, "text, md or json")->capture_default_str();

  auto* render = app.add_subcommand("render", "Draw a demo, its episode's obstacles, rays and a learner's rollout");
  render->add_option("--suite", suite_name, "Suite")->capture_default_str();
  render->add_option("--setting", setting, "Setting")->required();
  render->add_option("--demo", demo, "Demo id")->required()->check(CLI::NonNegativeNumber);
  std::string render_learner;
  render->add_option("--learner", render_learner, "Learner whose rollout to draw (none: the demo only)");
  render->add_option("--dataset", dataset_path, "Dataset file (default: generate)");
  render->add_option("--dataset-seed", seed, "Seed of the generated dataset")->capture_default_str();
  render->add_option("--budget", budget, "Budget (smoke: small dataset)")->capture_default_str();
  render->add_option("--episode", episode, "Episode index (its seed is the evaluated one)")
      ->check(CLI::NonNegativeNumber);
  int run_seed = 0;
  render->add_option("--run-seed", run_seed, "Run seed of the evaluated episode")->check(CLI::NonNegativeNumber);
  render->add_option("--step", ray_step, "Draw the rays at this step")->check(CLI::NonNegativeNumber);
  render->add_option("--out", out, "Output .svg or .png")->required();
  std::string model_dir;
  bool attention = false;
  render->add_option("--model", model_dir,
                     "Trained model folder (a run's seed_<k>.model, or its training checkpoint seed_<k>.ckpt) for a "
                     "trainable learner");
  std::vector<int> scene_frames;
  render
      ->add_option("--scene-frames", scene_frames,
                   "MuJoCo suites: also write MuJoCo's rendered view of the demo and the rollout side by side at "
                   "these steps, as <out stem>-scene-<step>.png")
      ->delimiter(',');
  std::string video;
  render->add_option("--video", video, "MuJoCo suites: the same views, every step, as an MP4 (real time)");
  render->add_flag("--attention", attention,
                   "Draw the attention over demo steps beside the rollout (DDT; every suite)");
  render->add_option("--learner-option", learner_options,
                     "Learner option key=value, as for run (e.g. DDT eval_policy=sample); repeatable");
  std::string q_probe;
  render->add_option("--q-probe", q_probe,
                     "Also write a CSV of the critic's action values along the rollout (DDT: --model a training "
                     "checkpoint, seed_<k>.ckpt)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "osil-bench: %s (see --help)\n", e.what());
    return 2;
  }

  try {
    for (const std::string& p : plugins) load_plugin(p);
    if (list->parsed()) return options_of.empty() ? cmd_list() : cmd_list_options(options_of);
    if (demos->parsed()) {
      auto suite = SuiteRegistry::instance().create(suite_name);
      suite->require_setting(setting.substr(0, setting.find(':')));
      const Dataset d = suite->generate_dataset(setting, seed, parse_budget(budget).dataset_scale);
      save_dataset(d, out);
      std::fprintf(stderr, "osil-bench: wrote %zu demos (%s) to %s\n", d.demos.size(), setting.c_str(), out.c_str());
      return 0;
    }
    if (experts->parsed()) {
      auto suite = SuiteRegistry::instance().create(suite_name);
      if (expert_settings.empty())
        for (const SettingInfo& i : suite->settings()) expert_settings.push_back(i.name);
      for (const std::string& s : expert_settings) {
        suite->require_setting(s.substr(0, s.find(':')));
        std::cout << suite->expert_report(s, expert_variants, seed).dump() << std::endl;
      }
      return 0;
    }
    if (verify->parsed()) {
      VerifyOptions o;
      o.paths = verify_paths;
      o.schema_path = verify_schema;
      o.datasets = !verify_no_datasets;
      const VerifyReport r = verify_runs(o);
      for (const std::string& p : r.problems) std::cerr << p << "\n";
      std::fprintf(stderr,
                   "osil-bench: verified %d run files (%d of an older schema version, %d cell ids recomputed, %d "
                   "datasets regenerated): %zu problem(s)\n",
                   r.files, r.unversioned, r.cell_ids_checked, r.datasets_checked, r.problems.size());
      return r.problems.empty() ? 0 : 1;
    }
    // The request `run` and `plan` share.
    const auto base_request = [&] {
      RunRequest req;
      req.suite = suite_name;
      req.settings = settings;
      req.learner = learner_name;
      req.variant = variant;
      req.seeds = seeds;
      req.first_seed = first_seed;
      req.budget = budget;
      req.out_dir = out.empty() ? "out/" + suite_name + "-" + learner_name : out;
      req.splits = splits;
      return req;
    };
    if (run->parsed() && !run_plan_path.empty()) {
      // Everything about a cell comes from the plan; flags that would choose cells are refused, not ignored.
      for (const char* flag : {"--suite", "--setting", "--learner", "--seeds", "--budget", "--first-seed", "--out",
                               "--dataset", "--learner-option", "--variant", "--model", "--splits"})
        if (run->count(flag) > 0)
          throw InputError(std::string(flag) + " cannot be combined with --plan (the plan file names every cell)");
      PlanRunOptions po;
      po.plan_path = run_plan_path;
      po.progress = !no_progress;
      po.force = force;
      po.dry_run = dry_run;
      po.rows = plan_rows;
      po.seeds = plan_seeds;
      RunRequest shard_req;
      parse_shard(shard, shard_req);
      po.shard_index = shard_req.shard_index;
      po.shard_count = shard_req.shard_count;
      const PlanFile pf = read_plan_file(run_plan_path);  // validate before starting workers
      if (jobs > 1 && !dry_run) return run_jobs(jobs, argc, argv, pf.out_dir, quiet, /*shard_children=*/false);
      const int failed = run_plan(po);
      if (!dry_run && shard.empty() && !worker) {
        const json board = metrics::build_leaderboard(metrics::load_runs({pf.out_dir}), metrics::BootstrapDef{});
        write_json_file(pf.out_dir + "/leaderboard.json", board);
      }
      return failed ? 1 : 0;
    }
    if (dry_run) throw InputError("--dry-run needs --plan");
    if (!plan_rows.empty()) throw InputError("--plan-row needs --plan");
    if (!plan_seeds.empty()) throw InputError("--plan-seed needs --plan");
    if (run->parsed()) {
      RunRequest req = base_request();
      req.dataset_path = dataset_path;
      req.dataset_seed = seed;
      req.force = force;
      req.progress = !no_progress;
      parse_shard(shard, req);
      req.learner_options = parse_learner_options(learner_options);
      req.model_dir = run_model;
      req.write_leaderboard = !worker;
      if (jobs > 1) {
        if (!shard.empty()) throw InputError("--jobs and --shard cannot be combined");
        osil::plan(req);  // validate names before starting workers
        return run_jobs(jobs, argc, argv, req.out_dir, quiet, /*shard_children=*/true);
      }
      std::string table;
      const int failed = osil::run(req, &table);
      if (!quiet) std::cout << table << std::flush;
      std::fprintf(stderr, "osil-bench: results in %s (leaderboard.json)\n", req.out_dir.c_str());
      return failed ? 1 : 0;
    }
    if (plan_cmd->parsed()) {
      RunRequest req = base_request();
      req.learner_options = parse_learner_options(learner_options);
      if (!plan_write.empty()) {
        if (out.empty()) throw InputError("plan --write needs --out (the folder the plan's runs write to)");
        const auto added = add_to_plan_file(plan_write, req, plan_description);
        std::fprintf(stderr, "osil-bench: %zu cells in %s\n", added.size(), plan_write.c_str());
        return 0;
      }
      if (!plan_description.empty()) throw InputError("--description needs --write");
      const auto cells = osil::plan(req);
      for (size_t i = 0; i < cells.size(); ++i)
        std::cout << json{{"index", i},
                          {"suite", cells[i].suite},
                          {"setting", cells[i].setting},
                          {"learner", cells[i].learner},
                          {"variant", cells[i].variant},
                          {"seed", cells[i].seed},
                          {"learner_config_hash", cells[i].learner_config_hash},
                          {"splits", cells[i].splits},
                          {"cell_id", cells[i].cell_id},
                          {"path", cells[i].path}}
                         .dump()
                  << "\n";
      return 0;
    }
    if (lb->parsed()) {
      const metrics::LoadedRuns loaded = metrics::load_runs(inputs);
      metrics::BootstrapDef def;
      def.reps = reps;
      def.seed = bootstrap_seed;
      const json board = metrics::build_leaderboard(loaded, def);
      if (format != "html") {
        const std::string text = metrics::format_leaderboard(board, format);  // validates --format first
        if (!figures_dir.empty()) draw_leaderboard_figures(board, figures_dir);
        std::cout << text;
        return 0;
      }
      // The page embeds the figures; without --figures they are drawn into a temporary folder and removed.
      const bool keep = !figures_dir.empty();
      const std::string dir =
          keep ? figures_dir
               : (std::filesystem::temp_directory_path() / ("osil-bench-figures-" + std::to_string(::getpid())))
                     .string();
      std::string page;
      try {
        page = leaderboard_html(board, draw_leaderboard_figures(board, dir));
      } catch (...) {
        if (!keep) std::filesystem::remove_all(dir);
        throw;
      }
      if (!keep) std::filesystem::remove_all(dir);
      std::cout << page;
      return 0;
    }
    if (compare->parsed()) {
      metrics::BootstrapDef def;
      def.reps = reps;
      def.seed = bootstrap_seed;
      const json c =
          metrics::compare_runs(metrics::load_runs({compare_baseline}), metrics::load_runs({compare_candidate}), def);
      std::cout << metrics::format_comparison(c, format);
      return 0;
    }
    if (curves->parsed()) {
      std::vector<metrics::CurveInput> in;
      for (const std::string& a : curve_inputs) {
        // LABEL=PATH, unless the whole argument is an existing path (a folder may contain '=').
        const size_t eq = a.find('=');
        if (eq != std::string::npos && eq > 0 && !std::filesystem::exists(a))
          in.push_back({a.substr(0, eq), a.substr(eq + 1)});
        else
          in.push_back({"", a});
      }
      curve_def.metrics.clear();
      for (size_t b = 0; b <= curve_metrics.size();) {
        const size_t e = std::min(curve_metrics.find(',', b), curve_metrics.size());
        if (e > b) curve_def.metrics.push_back(curve_metrics.substr(b, e - b));
        b = e + 1;
      }
      const json c = metrics::build_curves(in, curve_def);
      const std::string table = metrics::format_curves(c, format);  // validates --format before drawing
      if (!curves_out.empty()) {
        const std::filesystem::path parent = std::filesystem::path(curves_out).parent_path();
        if (!parent.empty()) make_dirs(parent.string());
        draw_curves(c, curves_out);
      }
      std::cout << table;
      return 0;
    }
    if (render->parsed()) {
      auto suite = SuiteRegistry::instance().create(suite_name);
      const Dataset d = dataset_for(*suite, setting, dataset_path, seed, budget);
      std::unique_ptr<Learner> learner;
      if (!render_learner.empty()) {
        learner =
            configured_learner(render_learner, *suite, parse_budget(budget), parse_learner_options(learner_options));
        auto env = suite->make_env(setting, d);
        learner->setup({env->observation_space(), env->action_space(), env->horizon()});
        if (!model_dir.empty()) learner->load(model_dir);
      }
      const std::filesystem::path parent = std::filesystem::path(out).parent_path();
      if (!parent.empty()) make_dirs(parent.string());
      RenderRequest req;
      req.setting = setting;
      req.dataset = &d;
      req.demo = demo;
      req.learner = learner.get();
      req.run_seed = run_seed;
      req.episode = episode;
      req.ray_step = ray_step;
      req.attention = attention;
      req.out = out;
      req.q_probe = q_probe;
      req.scene_steps = scene_frames;
      req.video = video;
      std::cout << osil::render(*suite, req) << "\n";
      return 0;
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "osil-bench: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "osil-bench: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
