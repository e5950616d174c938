// SPDX-License-Identifier: MIT
#include "suites/mujoco/mj_suite.h"

#include <array>
#include <map>

#include "suites/core/error.h"
#include "suites/core/rng.h"

namespace osil::mujoco {
namespace {

constexpr int kSmokeDemos = 12;  // smoke datasets: 6 seen + 6 new_demo, then 4 val_demo
constexpr int kSmokeSeen = 6;
constexpr int kSmokeVal = 4;
constexpr int kMaxAttemptsPerDemo = 20;  // an expert that fails this often on one task has a bug
const char* kOptionKeys =
    "horizon, start_noise, demos, seen, val, style and random_action_p and random_action_max (sweep), shift "
    "(manipulation)";

}  // namespace

namespace {
json task_json(const MjSetting& s, const MjTask& t) {
  const MjTaskDef& d = t.def();
  return {{"task", t.def().name},
          {"disturbance", s.disturb},
          {"disturbance_definition", t.disturbance_definition()},
          {"horizon", d.horizon},
          {"frame_skip", d.frame_skip},
          {"model", d.model},
          {"start_noise", d.start_noise},
          {"start_noise_unit", d.start_noise_unit},
          {"terminate_on_success", d.terminate_on_success},
          {"success", t.success_definition()},
          {"demos", s.demos},
          {"seen", s.seen},
          {"val", s.val}};
}
}  // namespace

json MjSetting::to_json() const {
  if (!multi()) return task_json(*this, *make_task(task, options));
  json per_task = json::object();
  for (const std::string& t : tasks) per_task[t] = task_json(*this, *make_task(t, options));
  return {
      {"task", task}, {"tasks", per_task}, {"demos_per_task", demos}, {"seen_per_task", seen}, {"val_per_task", val}};
}

MultiTaskEnv::MultiTaskEnv(std::vector<std::unique_ptr<MjEnv>> envs) : envs_(std::move(envs)) {
  if (envs_.empty()) throw std::logic_error("MultiTaskEnv needs at least one env");
  current_ = envs_[0].get();
  obs_space_ = envs_[0]->observation_space();
  for (const auto& e : envs_) {
    if (e->observation_space().dim() != obs_space_.dim() || e->action_space().dim() != action_space().dim() ||
        e->sim_dim() != sim_dim())
      throw std::logic_error("MultiTaskEnv: the tasks' layouts differ");
    horizon_ = std::max(horizon_, e->horizon());
  }
  // The layout is shared; what each object slot holds depends on the task (grasp: target, then blockers).
  for (size_t i = 3; i + 2 < obs_space_.dim(); ++i)
    obs_space_.names[i] = "object " + std::to_string((i - 3) / 3) + " " + "xyz"[(i - 3) % 3] +
                          " [m] (grasp: 0 the target, 1-3 blockers; stack, collect: cubes, slot 3 zero)";
}

MjEnv& MultiTaskEnv::task_env(int world) {
  if (world < 0 || static_cast<size_t>(world) >= envs_.size())
    throw InputError("demo of task " + std::to_string(world) + "; this multi-task setting has tasks 0.." +
                     std::to_string(envs_.size() - 1));
  return *envs_[static_cast<size_t>(world)];
}

const float* MultiTaskEnv::reset(const EpisodeSpec& spec) {
  if (!spec.demo) throw InputError("MultiTaskEnv::reset needs a demo (its task and variant)");
  current_ = &task_env(spec.demo->variant.world);
  return current_->reset(spec);
}

MjSuite::MjSuite(std::string family) : family_(std::move(family)) {
  tasks_ = family_ == "gymnasium"      ? gym_task_names()
           : family_ == "metaworld"    ? metaworld_task_names()
           : family_ == "manipulation" ? manipulation_task_names()
                                       : throw std::logic_error("unknown MuJoCo suite family '" + family_ + "'");
}

std::string MjSuite::description() const {
  if (family_ == "gymnasium")
    return "Gymnasium MuJoCo Reacher-v5 and Pusher-v5 (own MJCF models): 60 seen / 240 new / 60 val demos from "
           "scripted experts; disturbance = a push on the arm";
  if (family_ == "metaworld")
    return "Meta-World-like manipulation (a mocap-driven floating gripper, own MJCF models): shelf-place, "
           "peg-insert-side, pick-place-hole, sweep; disturbance = forced drop or random actions (paper App. E.4)";
  return "Desk manipulation of the DDT paper's complex-planning tasks (App. E.2; own MJCF models, the mocap gripper "
         "on a 70 x 50 cm desk): grasp a blocked target, stack three cubes, collect three cubes into an area, and "
         "the three in one multi-task setting; failure = an object off the desk (grasp: or touching a blocker)";
}

std::vector<SettingInfo> MjSuite::settings() const {
  std::vector<SettingInfo> out;
  if (family_ == "manipulation") {
    for (const std::string& t : tasks_)
      out.push_back({t, t + ", " + std::to_string(make_task(t)->def().horizon) + " steps, 60 seen / 240 new demos"});
    out.push_back({"multi-task", "grasp, stack and collect in one learner: 20 seen / 80 new demos per task"});
    return out;
  }
  for (const std::string& t : tasks_) {
    const auto task = make_task(t);
    const std::string base = task->def().name + ", " + std::to_string(task->def().horizon) + " steps";
    out.push_back({t + "/no-disturbance", base + ", no disturbance"});
    out.push_back(
        {t + "/disturbance", base + ", " + task->disturbance_definition().value("name", "") + " disturbance"});
  }
  return out;
}

json MjSuite::success_definition() const {
  json per_task = json::object();
  for (const std::string& t : tasks_) per_task[t] = make_task(t)->success_definition();
  return per_task;
}

MjSetting MjSuite::parse(const std::string& setting) const {
  MjSetting s;
  s.name = setting;
  const SettingOverrides parts = split_setting(setting, kOptionKeys);
  const std::string& base = parts.base;
  const size_t slash = base.find('/');
  s.task = base.substr(0, slash);
  const std::string mode = slash == std::string::npos ? "" : base.substr(slash + 1);
  bool known = false;
  for (const std::string& t : tasks_) known |= t == s.task;
  const bool desk = family_ == "manipulation";
  if (desk && base == "multi-task") {
    known = true;
    s.tasks = tasks_;
    s.demos = 100, s.seen = 20, s.val = 20;  // the paper's 100 per task, 20 of them for training
  } else {
    s.tasks = {s.task};
  }
  if (!known || (desk ? slash != std::string::npos : mode != "no-disturbance" && mode != "disturbance")) {
    std::vector<std::string> names;
    for (const SettingInfo& i : settings()) names.push_back(i.name);
    throw InputError("unknown setting '" + base + "' for suite '" + family_ + "'; expected one of: " + join(names) +
                     " (optionally followed by :key=value,... overrides)");
  }
  s.disturb = mode == "disturbance";
  for (const auto& [key, value] : parts.items) {
    const std::string what = "setting '" + setting + "': option " + key;
    if (key == "horizon")
      s.options.horizon = static_cast<int>(parse_integer_in(what, value, 1, 100000));
    else if (key == "start_noise")
      s.options.start_noise = parse_number_in(what, value, 0, 1);
    else if (key == "random_action_max" || key == "random_action_p" || key == "style") {
      if (s.task != "sweep") throw InputError(what + " applies to sweep only");
      if (key == "random_action_max")
        s.options.random_action_max = static_cast<int>(parse_integer_in(what, value, 0, 100000));
      else if (key == "random_action_p")
        s.options.random_action_p = parse_number_in(what, value, 0, 1);
      else if (value == "carry" || value == "push")
        s.options.sweep_style = value;
      else
        throw InputError(what + ": '" + value + "' is not a sweep style; expected carry (Meta-World's) or push");
    } else if (key == "shift") {
      if (family_ != "manipulation") throw InputError(what + " applies to the manipulation suite only");
      s.options.shift = parse_number_in(what, value, 0, 0.2);
      s.disturb = s.options.shift > 0;  // the shift is these settings' disturbance
    } else if (key == "demos")
      s.demos = static_cast<int>(parse_integer_in(what, value, 2, 100000));
    else if (key == "seen")
      s.seen = static_cast<int>(parse_integer_in(what, value, 1, 100000));
    else if (key == "val")
      s.val = static_cast<int>(parse_integer_in(what, value, 0, 100000));
    else
      throw InputError("setting '" + setting + "': unknown option '" + key + "'; expected one of: " + kOptionKeys);
  }
  if (s.seen >= s.demos)
    throw InputError("setting '" + setting + "': seen (" + std::to_string(s.seen) + ") must be below demos (" +
                     std::to_string(s.demos) + ")");
  return s;
}

json MjSuite::setting_config(const std::string& setting) const { return parse(setting).to_json(); }

bool run_expert_episode(MjEnv& env, const std::vector<double>& params, uint64_t seed, bool disturb, Demo* record) {
  const MjTask& task = env.task();
  const size_t od = task.def().obs_space.dim(), sd = task.def().sim_dim, fd = env.full_state_dim();
  std::unique_ptr<MjTask::Expert> expert = task.make_expert();
  expert->reset(params);
  const float* obs = env.reset_variant(params, seed, disturb);
  if (record) {
    record->variant.world = 0;
    record->variant.params = params;
    record->states.clear(), record->actions.clear(), record->sim_states.clear(), record->full_states.clear();
  }
  std::vector<float> action(task.def().act_space.dim());
  std::vector<double> sim(sd), full(fd);
  for (int t = 1;; ++t) {
    if (record) {
      record->states.insert(record->states.end(), obs, obs + od);
      env.sim_state(sim.data());
      record->sim_states.insert(record->sim_states.end(), sim.begin(), sim.end());
      env.full_state(full.data());
      record->full_states.insert(record->full_states.end(), full.begin(), full.end());
    }
    expert->act(env.model(), env.mutable_data(), action.data());
    const StepResult& r = env.step(action.data());
    // Record the action the env applied (clipped), so replaying the demo reproduces it exactly.
    if (record) record->actions.insert(record->actions.end(), env.applied_action().begin(), env.applied_action().end());
    obs = r.obs;
    if (r.terminated || r.truncated) {
      if (record) record->length = t;
      return r.info.success;
    }
  }
}

bool record_expert_demo(MjEnv& env, const std::vector<double>& params, uint64_t seed, Demo& out) {
  return run_expert_episode(env, params, seed, /*disturb=*/false, &out);
}

namespace {
// Demo i of a task draws its variant and start from these streams, so it depends on i alone. The multi-task
// setting draws its own demos ("multi-task/<task>"), so none of them is a demo of a single-task setting.
std::string demo_stream(const MjSetting& s, const std::string& task) {
  return "mujoco/" + (s.multi() ? "multi-task/" + task : task);
}
uint64_t variant_seed(uint64_t dataset_seed, const std::string& stream, int demo, int attempt) {
  return derive_seed(dataset_seed, stream + "/variant", static_cast<uint64_t>(demo), static_cast<uint64_t>(attempt));
}
uint64_t start_seed(uint64_t dataset_seed, const std::string& stream, int demo, int attempt) {
  return derive_seed(dataset_seed, stream + "/start", static_cast<uint64_t>(demo), static_cast<uint64_t>(attempt));
}
}  // namespace

json MjSuite::expert_report(const std::string& setting, int variants, uint64_t dataset_seed) const {
  if (variants < 1) throw InputError("expert report: variants must be at least 1");
  const MjSetting s = parse(setting);
  std::map<std::string, std::array<int, 3>> regions;  // region -> {variants, successes, successes disturbed}
  std::array<int, 3> total = {0, 0, 0};
  std::vector<std::string> experts;
  int expert_version = 0;
  for (const std::string& task_name : s.tasks) {
    const auto task = make_task(task_name, s.options);
    experts.push_back(task->expert_name());
    expert_version = std::max(expert_version, task->expert_version());
    MjEnv env(task, s.disturb);
    const std::string stream = demo_stream(s, task_name);
    for (int i = 0; i < variants; ++i) {
      Rng rng(variant_seed(dataset_seed, stream, i, 0));
      const std::vector<double> params = task->sample_variant(rng);
      const uint64_t start = start_seed(dataset_seed, stream, i, 0);
      const std::array<int, 3> one = {1, run_expert_episode(env, params, start, false) ? 1 : 0,
                                      s.disturb && run_expert_episode(env, params, start, true) ? 1 : 0};
      const std::string region = s.multi() ? task_name : task->variant_region(params);
      std::array<int, 3>& r = regions[region];
      for (int k = 0; k < 3; ++k) r[k] += one[k], total[k] += one[k];
    }
  }
  const auto rates = [&](const std::array<int, 3>& r) {
    json j = {{"variants", r[0]}, {"success", r[1]}, {"success_rate", static_cast<double>(r[1]) / r[0]}};
    if (s.disturb) j["success_disturbed"] = r[2], j["success_rate_disturbed"] = static_cast<double>(r[2]) / r[0];
    return j;
  };
  json per_region = json::object();
  for (const auto& [name, r] : regions) per_region[name] = rates(r);
  return {{"suite", name()},
          {"setting", setting},
          {"expert", experts.size() == 1 ? json(experts[0]) : json(experts)},
          {"expert_version", expert_version},
          {"dataset_seed", dataset_seed},
          {"overall", rates(total)},
          {"regions", per_region}};
}

namespace {
size_t padded_full_state_dim(const MjSetting& s) {
  size_t dim = 0;
  for (const std::string& t : s.tasks)
    dim = std::max(dim, full_state_size(*bundled_model(make_task(t, s.options)->def().model)));
  return dim;
}
}  // namespace

Dataset MjSuite::generate_dataset(const std::string& setting, uint64_t seed, const std::string& scale) const {
  if (scale != "full" && scale != "smoke")
    throw InputError("unknown dataset scale '" + scale + "'; expected one of: full, smoke");
  const MjSetting s = parse(setting);
  const int n = scale == "smoke" ? kSmokeDemos : s.demos;
  const int n_seen = scale == "smoke" ? kSmokeSeen : s.seen;
  const int n_val = scale == "smoke" ? kSmokeVal : s.val;
  const size_t full_dim = padded_full_state_dim(s);
  Dataset d;
  d.suite = family_;
  d.setting = setting;
  d.seed = seed;
  d.scale = scale;
  d.full_state_dim = full_dim;
  d.worlds = json::array();
  d.expert_version = 0;
  std::vector<std::string> experts;
  int rejected = 0;
  for (size_t world = 0; world < s.tasks.size(); ++world) {
    const auto task = make_task(s.tasks[world], s.options);
    MjEnv env(task, false);
    experts.push_back(task->expert_name());
    d.expert_version = std::max(d.expert_version, task->expert_version());
    d.obs_dim = task->def().obs_space.dim();
    d.act_dim = task->def().act_space.dim();
    d.sim_dim = task->def().sim_dim;
    d.worlds.push_back({{"task", s.tasks[world]}, {"model", task->def().model + ".xml"}});
    const std::string stream = demo_stream(s, s.tasks[world]);
    // Variants are drawn per demo index and retried with a fresh draw when the expert fails, so demo i does not
    // depend on how many attempts demo i-1 needed. Only successful demos are kept (the authors filter theirs too).
    for (int i = 0; i < n + n_val; ++i) {  // demo i's variant depends on i alone, so val demos change no other
      Demo demo;
      bool ok = false;
      for (int attempt = 0; attempt < kMaxAttemptsPerDemo && !ok; ++attempt) {
        Rng rng(variant_seed(seed, stream, i, attempt));
        const std::vector<double> params = task->sample_variant(rng);
        ok = record_expert_demo(env, params, start_seed(seed, stream, i, attempt), demo);
        if (!ok) ++rejected;
      }
      if (!ok)
        throw std::runtime_error("expert '" + task->expert_name() + "' failed " + std::to_string(kMaxAttemptsPerDemo) +
                                 " variants in a row for demo " + std::to_string(i));
      demo.variant.world = static_cast<int>(world);
      if (env.full_state_dim() < full_dim) {  // pad each step to the dataset's stride
        std::vector<double> padded(static_cast<size_t>(demo.length) * full_dim, 0.0);
        for (int t = 0; t < demo.length; ++t)
          std::copy_n(demo.full_states.data() + static_cast<size_t>(t) * env.full_state_dim(), env.full_state_dim(),
                      padded.data() + static_cast<size_t>(t) * full_dim);
        demo.full_states = std::move(padded);
      }
      demo.id = static_cast<int>(d.demos.size());
      // The variants are i.i.d., so each task's first n_seen demos are as random a split as any shuffle.
      d.splits[i < n_seen ? "seen" : i < n ? "new_demo" : "val_demo"].push_back(demo.id);
      d.demos.push_back(std::move(demo));
    }
  }
  d.expert = experts.size() == 1 ? experts[0] : join(experts, "+");
  int horizon = 0;
  for (const std::string& t : s.tasks) horizon = std::max(horizon, make_task(t, s.options)->def().horizon);
  const int kept = static_cast<int>(d.demos.size());
  d.generator = {{"task", s.task},
                 {"horizon", horizon},
                 {"frame_skip", make_task(s.tasks[0], s.options)->def().frame_skip},
                 {"demos", n},
                 {"seen", n_seen},
                 {"val", n_val},
                 {"expert_rejected_variants", rejected},
                 {"expert_success_rate", static_cast<double>(kept) / (kept + rejected)}};
  if (s.multi()) d.generator["tasks"] = s.tasks;
  return d;
}

void MjSuite::validate_dataset(const Dataset& d, const std::string& setting) const {
  const MjSetting s = parse(setting);
  if (d.suite != family_) throw InputError("dataset is for suite '" + d.suite + "', expected '" + family_ + "'");
  const std::string dataset_task = d.generator.value("task", "");
  if (dataset_task != s.task)
    throw InputError("dataset holds demos of task '" + dataset_task + "' but setting '" + setting + "' is task '" +
                     s.task + "'");
  const size_t full_dim = padded_full_state_dim(s);  // no mjData needed to check sizes
  std::vector<size_t> params;
  for (const std::string& t : s.tasks) {
    const auto task = make_task(t, s.options);
    if (d.obs_dim != task->def().obs_space.dim() || d.act_dim != task->def().act_space.dim() ||
        d.sim_dim != task->def().sim_dim || d.full_state_dim != full_dim)
      throw InputError("dataset has obs_dim " + std::to_string(d.obs_dim) + ", act_dim " + std::to_string(d.act_dim) +
                       ", sim_dim " + std::to_string(d.sim_dim) + ", full_state_dim " +
                       std::to_string(d.full_state_dim) + "; task '" + t + "' needs " +
                       std::to_string(task->def().obs_space.dim()) + ", " +
                       std::to_string(task->def().act_space.dim()) + ", " + std::to_string(task->def().sim_dim) + ", " +
                       std::to_string(full_dim));
    Rng probe(0);
    params.push_back(task->sample_variant(probe).size());
  }
  for (const Demo& demo : d.demos) {
    if (demo.variant.world < 0 || static_cast<size_t>(demo.variant.world) >= s.tasks.size())
      throw InputError("dataset demo " + std::to_string(demo.id) + " is of task " + std::to_string(demo.variant.world) +
                       "; setting '" + setting + "' has " + std::to_string(s.tasks.size()) + " task(s)");
    const size_t want = params[static_cast<size_t>(demo.variant.world)];
    if (demo.variant.params.size() != want)
      throw InputError("dataset demo " + std::to_string(demo.id) + " has " +
                       std::to_string(demo.variant.params.size()) + " variant params; task '" +
                       s.tasks[static_cast<size_t>(demo.variant.world)] + "' uses " + std::to_string(want));
  }
}

std::unique_ptr<Env> MjSuite::make_env(const std::string& setting, const Dataset& d) const {
  const MjSetting s = parse(setting);
  if (!s.multi()) return std::make_unique<MjEnv>(make_task(s.task, s.options), s.disturb);
  std::vector<std::unique_ptr<MjEnv>> envs;
  for (const std::string& t : s.tasks) {
    envs.push_back(std::make_unique<MjEnv>(make_task(t, s.options), s.disturb));
    envs.back()->set_full_state_stride(std::max(d.full_state_dim, envs.back()->full_state_dim()));
  }
  return std::make_unique<MultiTaskEnv>(std::move(envs));
}

struct GymnasiumSuite : MjSuite {
  GymnasiumSuite() : MjSuite("gymnasium") {}
};
struct MetaWorldSuite : MjSuite {
  MetaWorldSuite() : MjSuite("metaworld") {}
};
OSIL_REGISTER_SUITE(GymnasiumSuite, "gymnasium");
OSIL_REGISTER_SUITE(MetaWorldSuite, "metaworld");
struct ManipulationSuite : MjSuite {
  ManipulationSuite() : MjSuite("manipulation") {}
};
OSIL_REGISTER_SUITE(ManipulationSuite, "manipulation");

}  // namespace osil::mujoco
