// SPDX-License-Identifier: MIT
// The learner API. A Learner trains on the `seen` demos of a setting (choosing what it may on the val demos) and
// then binds to one demonstration at a time: Learner::imitator(demo) does the per-demo work once (DDT: encode the demo,
// project keys and values) and returns an Imitator whose act() runs only the per-step path.
//
// Registration is one line per learner: OSIL_REGISTER_LEARNER(MyLearner, "name", "one-line description").
// External learners: a shared library exporting `osil_plugin_abi` and `osil_register_plugin` (see
// OSIL_DEFINE_PLUGIN below), loaded with --plugin path/to/lib.so.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "suites/core/demo.h"
#include "suites/core/env.h"
#include "suites/core/io.h"
#include "suites/core/suite.h"

namespace osil {

/// Named budgets: how much a run may spend. `paper` is the paper's hyper-parameters (for a GPU); the others are
/// sized for a 2-core machine.
struct Budget {
  std::string name = "quick";
  std::string dataset_scale = "full";  ///< "smoke" uses a few demos.
  int min_episodes_per_split = 300;    ///< Enough that a split's success rate has a standard error <= 0.029.
  json to_json() const;
};
/// smoke, quick, standard, paper; throws InputError listing them.
Budget parse_budget(const std::string& name);
std::vector<std::string> budget_names();

/// Progress reports from long training; the runner draws the bar.
class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  /// fraction in [0, 1] of this learner's training; note is a short status ("updates 1200, loss 0.3").
  virtual void training(double fraction, const std::string& note) = 0;
};

/// What a learner knows of the task family before it sees a demo.
struct TaskSpaces {
  Box observation;
  Box action;
  int horizon = 0;
};

/// What a learner may use while it trains: the training demos and the validation demos, never a test split. The
/// demos are the runner's copies of the dataset's (a learner holds no view of the dataset or the suite), so no
/// test demo is reachable from here (tests/benchmark/runner_test.cc checks it).
struct TrainContext {
  std::string setting;
  std::vector<const Demo*> seen;                   ///< The training demos.
  std::vector<const Demo*> val_demo;               ///< Validation demos of the training worlds (for new_demo).
  std::vector<const Demo*> val_map;                ///< Validation demos of worlds of their own (for new_map).
  std::function<std::unique_ptr<Env>()> make_env;  ///< A fresh env of the setting (training may step many).
  Budget budget;
  uint64_t seed = 0;                 ///< The run seed; derive every stream from it.
  ProgressSink* progress = nullptr;  ///< May be null.
  std::string checkpoint_dir;        ///< Write checkpoints here; resume from them when present.
};

/// A policy bound to one demonstration. act() is deterministic; reset() marks the start of an episode.
class Imitator {
 public:
  virtual ~Imitator() = default;
  virtual void reset() {}
  /// obs: observation_space().dim() floats; action: action_space().dim() floats.
  virtual void act(const float* obs, float* action) = 0;
  /// Attention-based imitators: the weights over the demo's steps behind the last act() (one per demo step).
  virtual bool attention(std::vector<float>* weights) const { return false; }
};

/// One option a learner takes (`--learner-option name=value`), for `osil-bench list --options <learner>`.
struct LearnerOption {
  std::string name, values, help;
};

/// Per-step diagnostics of a learner along one rollout, as CSV rows (render --q-probe).
class StepProbe {
 public:
  virtual ~StepProbe() = default;
  virtual std::string header() const = 0;  ///< The CSV header line, without its newline.
  /// The row of the step about to be taken: its index, the observation, the imitator's action and the env's
  /// simulator state (Env::sim_state); without a newline.
  virtual std::string row(int step, const float* obs, const float* action, const double* sim) = 0;
};

class Learner {
 public:
  virtual ~Learner() = default;
  /// The run's budget, given before config() is read: learners size themselves from it (DDT's presets).
  /// The suite's domain (Suite::domain: "maze", "robotics", "manipulation"), before set_budget: a learner may keep presets per domain
  /// (DDT's robotics reward).
  virtual void set_domain(const std::string& domain) {}
  virtual void set_budget(const Budget& budget) {}
  /// Overrides from the command line (--learner-option key=value), applied after set_budget. Learners without
  /// options refuse any; a learner with options throws InputError naming an unknown key or a bad value.
  virtual void set_options(const std::vector<std::pair<std::string, std::string>>& options);
  /// The options set_options takes, for `list --options`; empty for a learner without any.
  virtual std::vector<LearnerOption> options() const { return {}; }
  /// Hyper-parameters, recorded in run files and hashed into the cell id.
  virtual json config() const { return json::object(); }
  /// Called once before train / imitator / load.
  virtual void setup(const TaskSpaces& spaces) { spaces_ = spaces; }
  /// Parameter-free learners return at once.
  virtual void train(const TrainContext& context) {}
  virtual std::unique_ptr<Imitator> imitator(const Demo& demo) const = 0;
  /// What training cost, for the run file: at least {"env_steps", "updates"} for learners that train.
  virtual json training_summary() const { return {{"env_steps", 0}, {"updates", 0}}; }
  /// Everything imitator() needs; parameter-free learners write nothing.
  virtual void save(const std::string& dir) const {}
  virtual void load(const std::string& dir) {}
  /// How its imitators choose actions at evaluation, in words, for the run file's `protocol.actions`.
  virtual std::string evaluation_actions() const { return "deterministic"; }
  /// A learner's own per-step diagnostics along a rendered rollout (`render --q-probe`; DDT: its critics' values of
  /// probe moves), or null where it has none.
  virtual std::unique_ptr<StepProbe> step_probe(const Demo& demo, const Box& observation) const { return nullptr; }

 protected:
  TaskSpaces spaces_;
};

using LearnerFactory = std::function<std::unique_ptr<Learner>()>;

class LearnerRegistry {
 public:
  static LearnerRegistry& instance();
  /// Adds a learner; a duplicate name throws InputError (a plugin must not shadow a built-in learner).
  int add(const std::string& name, const std::string& description, LearnerFactory factory);
  std::unique_ptr<Learner> create(const std::string& name) const;  ///< Throws InputError listing the names.
  struct Entry {
    std::string name, description;
    LearnerFactory factory;
  };
  std::vector<Entry> entries() const;  ///< Sorted by name.

 private:
  std::vector<Entry> entries_;
};

#define OSIL_LEARNER_CONCAT_INNER(a, b) a##b
#define OSIL_LEARNER_CONCAT(a, b) OSIL_LEARNER_CONCAT_INNER(a, b)
#define OSIL_REGISTER_LEARNER(Class, name, description)                                                               \
  static const int OSIL_LEARNER_CONCAT(osil_learner_registered_, __LINE__) = ::osil::LearnerRegistry::instance().add( \
      name, description, [] { return std::unique_ptr<::osil::Learner>(new Class()); })

/// Bumped whenever a class above changes layout; plugins built against another version are refused.
// 2: Learner::evaluation_actions; 3: Suite::prefix_demo; 4: TrainContext holds demos only (val splits, no suite);
// 5: Learner::options, Learner::step_probe (for q_values)
inline constexpr int kPluginAbiVersion = 5;

/// Loads a plugin shared library and runs its registration; throws InputError naming the file on failure.
void load_plugin(const std::string& path);

}  // namespace osil

/// In a plugin: OSIL_DEFINE_PLUGIN { registry.add("name", "description", [] { ... }); }
#define OSIL_DEFINE_PLUGIN                                                                                 \
  extern "C" int osil_plugin_abi() { return ::osil::kPluginAbiVersion; }                                   \
  static void osil_plugin_body(::osil::LearnerRegistry& registry);                                         \
  extern "C" void osil_register_plugin(::osil::LearnerRegistry* registry) { osil_plugin_body(*registry); } \
  static void osil_plugin_body(::osil::LearnerRegistry& registry)
