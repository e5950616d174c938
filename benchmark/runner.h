// SPDX-License-Identifier: MIT
// The protocol runner. The unit of work is a cell (suite, setting, learner, seed, scored splits): train on `seen`
// (with the val demos at hand), then evaluate the chosen splits on a fixed list of episode seeds that is the same
// for every learner (common random numbers), with deterministic actions, and write one run file. Finished cells
// are skipped on a rerun.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "benchmark/learner.h"
#include "metrics/leaderboard.h"
#include "metrics/scores.h"

namespace osil {

/// 2: validation splits; learners see the training and val demos only; the scored splits are part of a cell.
inline constexpr int kProtocolVersion = metrics::kProtocolVersion;

struct RunRequest {
  std::string suite = "vpam";
  std::vector<std::string> settings;  ///< Empty: every setting of the suite.
  std::string learner = "match";
  /// A name for what the learner options change (e.g. "obstacles-bc"): runs go to <learner>+<variant>/ and the
  /// leaderboard shows them as that row. Empty: the learner's defaults (or an unnamed configuration).
  std::string variant;
  int seeds = 3;  ///< Run seeds first_seed .. first_seed + seeds - 1.
  int first_seed = 0;
  std::string budget = "quick";
  std::string out_dir = "out";
  std::string dataset_path;  ///< Use this dataset instead of generating one (one setting only).
  uint64_t dataset_seed = 0;
  int shard_index = 0, shard_count = 1;  ///< Run only cells with index % count == index.
  bool progress = false;                 ///< Draw a progress bar on stderr.
  bool force = false;                    ///< Rerun cells that already have a matching run file.
  std::vector<std::pair<std::string, std::string>> learner_options;  ///< --learner-option key=value
  /// Evaluate this trained model folder (a run's seed_<k>.model, or a training checkpoint) instead of training;
  /// one cell only. For re-scoring a model under other evaluation options (DDT eval_policy=sample).
  std::string model_dir;
  /// Which splits to score: "val" (seen and the validation splits: for choosing a configuration), "test" (the test
  /// splits: once a configuration is fixed), "all", or a comma-separated list of split names.
  std::string splits = "all";
  /// Write out_dir/plans/<suite>-<learner>-<budget>.plan.json and out_dir/leaderboard.json (a campaign's workers
  /// run one cell at a time and leave both to the campaign).
  bool write_summaries = true;
  /// Write out_dir/leaderboard.json (off in `--jobs` workers: the parent writes it once they are all done).
  bool write_leaderboard = true;
  /// Claim each cell before running it (benchmark/claim.h) and skip one another process holds. Off where the
  /// caller holds the claims (a campaign worker).
  bool claim_cells = true;
};

/// "key=value" flags as (key, value) pairs; throws InputError naming a flag without '='.
std::vector<std::pair<std::string, std::string>> parse_learner_options(const std::vector<std::string>& flags);

/// A registered learner configured as every run configures it: the suite's domain, then the budget, then the options.
std::unique_ptr<Learner> configured_learner(const std::string& name, const Suite& suite, const Budget& budget,
                                            const std::vector<std::pair<std::string, std::string>>& options);

/// The split names `spec` ("val", "test", "all" or a comma-separated list) stands for, in display order; throws
/// InputError naming a bad one.
std::vector<std::string> parse_splits(const std::string& spec);

/// Throws InputError unless `variant` is empty or 1..64 of letters, digits, '.', '_', '-', '='.
void validate_variant(const std::string& variant);

struct Cell {
  std::string suite, setting, learner, variant;
  int seed = 0;
  std::string path;                 ///< Run file.
  std::string cell_id;              ///< Hash of everything that determines the result.
  std::string learner_config_hash;  ///< Of the learner's config before setup (what the options resolve to).
  std::vector<std::string> splits;  ///< The splits the cell scores.
};

/// What a cell's id hashes: everything that determines its result. `variant` empty adds no field (older ids stay
/// valid); `model_dir` (an evaluated saved model) is appended to the hashed text when given.
struct CellIdentity {
  json suite, setting, setting_config, learner, learner_config, seed, budget, protocol, splits, dataset, code;
  std::string variant, model_dir;
};
std::string cell_id(const CellIdentity& identity);

/// Episodes per demo for a split of n demos: enough for min_episodes in the split, at least one.
int episodes_per_demo(int n_demos, int min_episodes);
/// The episode seed, shared by every learner: derived from the run seed, setting, split, demo and index.
uint64_t episode_seed(int run_seed, const std::string& setting, const std::string& split, int demo, int episode);

/// Evaluates a learner (already set up and trained) on the given splits (empty: every split). `on_episode` is
/// called after each episode. A split's episodes do not depend on which other splits are scored.
std::vector<metrics::EpisodeRecord> evaluate(const Suite& suite, const std::string& setting, const Dataset& dataset,
                                             const Learner& learner, int run_seed, const Budget& budget,
                                             const std::function<void()>& on_episode = {}, long* env_steps = nullptr,
                                             const std::vector<std::string>& splits = {});

/// Runs every cell of the request, writes run files, plan and leaderboard into out_dir. Returns the number of
/// cells that failed. Throws InputError for bad requests before anything is written.
int run(const RunRequest& request, std::string* table_out = nullptr);

/// The cells of a request in a stable order (settings as listed, then seeds).
std::vector<Cell> plan(const RunRequest& request);

/// A filesystem-safe relative folder for a setting ("single-map/obstacles/coords:horizon=50" ->
/// "single-map/obstacles/coords+horizon=50").
std::string setting_path(const std::string& setting);

}  // namespace osil
