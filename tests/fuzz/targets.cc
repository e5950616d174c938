// SPDX-License-Identifier: MIT
#include "tests/fuzz/targets.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>

#include "benchmark/campaign.h"
#include "benchmark/learner.h"
#include "benchmark/runner.h"
#include "benchmark/verify.h"
#include "ddt/checkpoint.h"
#include "ddt/ddt_learner.h"
#include "metrics/leaderboard.h"
#include "suites/core/demo.h"
#include "suites/core/error.h"
#include "suites/core/io.h"
#include "suites/core/suite.h"
#include "tests/ddt/tiny_ddt.h"

namespace osil::fuzz {
namespace {

namespace fs = std::filesystem;

// A scratch folder of this process, made once.
const fs::path& scratch() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("osil-fuzz-" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

void write_bytes(const fs::path& p, const uint8_t* data, size_t size) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

std::string as_string(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// The VPAM smoke setting a checkpoint is trained on, and a context to train or resume in `ckpt`.
struct TinyTask {
  std::unique_ptr<Suite> suite = SuiteRegistry::instance().create("vpam");
  std::string setting = "single-map/no-obstacles/coords";
  Dataset data = suite->generate_dataset(setting, 0, "smoke");
  TrainContext ctx(const std::string& ckpt) {
    TrainContext c;
    c.setting = setting;
    c.val_demo = data.split("val_demo");
    const auto seen = data.split("seen");
    c.seen.assign(seen.begin(), seen.begin() + std::min<size_t>(seen.size(), 4));
    c.make_env = [this] { return suite->make_env(setting, data); };
    c.seed = 5;
    c.checkpoint_dir = ckpt;
    return c;
  }
  std::unique_ptr<ddt::DdtLearner> learner() {
    auto l = std::make_unique<ddt::DdtLearner>();
    l->set_config(ddt::tiny_ddt(200));
    auto env = suite->make_env(setting, data);
    l->setup({env->observation_space(), env->action_space(), env->horizon()});
    return l;
  }
};

TinyTask& tiny_task() {
  static TinyTask task;
  return task;
}

// A finished tiny training's checkpoint and saved model, made once: what the checkpoint target damages.
const fs::path& base_checkpoint() {
  static const fs::path base = [] {
    const fs::path d = scratch() / "base";
    fs::remove_all(d);
    auto l = tiny_task().learner();
    l->train(tiny_task().ctx((d / "ckpt").string()));
    l->save((d / "model").string());
    return d;
  }();
  return base;
}

// A small run file and a plan, written by the runner itself.
const fs::path& base_runs() {
  static const fs::path base = [] {
    const fs::path d = scratch() / "runs";
    fs::remove_all(d);
    RunRequest r;
    r.settings = {"single-map/no-obstacles/coords"};
    r.learner = "match";
    r.seeds = 1;
    r.budget = "smoke";
    r.out_dir = d.string();
    run(r);
    r.learner = "replay";
    add_to_plan_file((d / "plan.json").string(), r, "fuzz seed");
    return d;
  }();
  return base;
}

}  // namespace

int dataset(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  json j;
  try {
    j = data[0] & 1 ? parse_cbor(as_string(data + 1, size - 1), "fuzz") : json::parse(data + 1, data + size);
  } catch (const json::exception&) {
    return 0;  // not JSON / CBOR: the reader's own clean error
  } catch (const InputError&) {
    return 0;
  }
  if ((data[0] & 2) && j.is_object()) {
    json body = j;
    body.erase("checksum");
    try {
      j["checksum"] = dataset_checksum(body);
    } catch (const json::type_error&) {
      // a string that is not UTF-8: no checksum to renew; the reader must refuse it
    }
  }
  try {
    dataset_from_json(j, "fuzz");
  } catch (const InputError&) {
  }
  return 0;
}

int run_file(const uint8_t* data, size_t size) {
  const fs::path dir = scratch() / "run-file";
  fs::create_directories(dir);
  const fs::path p = dir / "seed_0.json";
  write_bytes(p, data, size);
  try {
    const metrics::LoadedRuns runs = metrics::load_runs({p.string()});
    const json lb = metrics::build_leaderboard(runs, [] {
      metrics::BootstrapDef b;
      b.reps = 100;
      b.seed_demo_reps = 20;
      return b;
    }());
    metrics::format_leaderboard(lb, "text");
    metrics::format_leaderboard(lb, "md");
  } catch (const InputError&) {
  }
  try {
    VerifyOptions o;
    o.paths = {dir.string()};
    o.datasets = false;
    verify_runs(o);
  } catch (const InputError&) {
  }
  return 0;
}

int plan_file(const uint8_t* data, size_t size) {
  const fs::path p = scratch() / "plan.json";
  write_bytes(p, data, size);
  try {
    const PlanFile plan = read_plan_file(p.string());
    for (const PlanCell& c : plan.cells) cell_missing_reason(c);
  } catch (const InputError&) {
  }
  return 0;
}

int setting(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const std::vector<std::string> suites = SuiteRegistry::instance().names();
  static std::vector<std::unique_ptr<Suite>> made = [] {
    std::vector<std::unique_ptr<Suite>> v;
    for (const std::string& n : suites) v.push_back(SuiteRegistry::instance().create(n));
    return v;
  }();
  const Suite& suite = *made[data[0] % made.size()];
  try {
    suite.setting_config(as_string(data + 1, size - 1));
  } catch (const InputError&) {
  }
  return 0;
}

int learner_options(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const std::vector<LearnerRegistry::Entry> learners = LearnerRegistry::instance().entries();
  static std::unique_ptr<Suite> suite = SuiteRegistry::instance().create("vpam");
  const std::string name = learners[data[0] % learners.size()].name;
  std::vector<std::string> lines;
  std::stringstream in(as_string(data + 1, size - 1));
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  try {
    const auto options = parse_learner_options(lines);
    std::unique_ptr<Learner> l = configured_learner(name, *suite, parse_budget("smoke"), options);
    l->config();
  } catch (const InputError&) {
  }
  return 0;
}

int checkpoint(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const char* const kFiles[] = {"ckpt/state.json",  "ckpt/actor.pt",     "ckpt/critics.pt",
                                       "ckpt/buffers.bin", "model/config.json", "model/checksums.json"};
  const std::string file = kFiles[(data[0] & 7) % 6];
  const bool reseal = data[0] & 8;
  const fs::path base = base_checkpoint(), work = scratch() / "checkpoint";
  // libFuzzer's timer signal can interrupt the copy (EINTR): the harness's own file work is retried.
  for (int attempt = 0;; ++attempt) {
    try {
      fs::remove_all(work);
      fs::create_directories(work);
      fs::copy(base, work, fs::copy_options::recursive);
      break;
    } catch (const fs::filesystem_error& e) {
      if (e.code() != std::errc::interrupted || attempt == 10) throw;
    }
  }
  const fs::path target = work / file;
  write_bytes(target, data + 1, size - 1);
  const bool in_checkpoint = file.rfind("ckpt/", 0) == 0;
  if (reseal) {
    try {
      if (in_checkpoint) {
        json st = read_json_file((work / "ckpt/state.json").string());
        if (st.is_object() && st.contains("files")) {
          for (const char* f : {"actor.pt", "critics.pt", "buffers.bin"})
            st["files"][f] = ddt::file_checksum(work / "ckpt" / f);
          ddt::seal_checkpoint_state(st);
          write_json_file((work / "ckpt/state.json").string(), st);
        }
      } else if (file != "model/checksums.json") {
        write_json_file((work / "model/checksums.json").string(),
                        {{"actor.pt", ddt::file_checksum(work / "model/actor.pt")}});
      }
    } catch (const InputError&) {
      // state.json itself is what the input replaced and it is not JSON: nothing to renew
    }
  }
  const fs::path folder = in_checkpoint ? work / "ckpt" : work / "model";
  try {
    tiny_task().learner()->load(folder.string());
  } catch (const InputError&) {
  }
  // Resuming: a damaged checkpoint is moved aside and training starts over (seconds), so resume only where the
  // checksums were renewed and the readers behind them are what is tested.
  if (in_checkpoint && reseal) {
    try {
      tiny_task().learner()->train(tiny_task().ctx(folder.string()));
    } catch (const InputError&) {
    }
  }
  return 0;
}

const std::vector<NamedTarget>& all_targets() {
  static const std::vector<NamedTarget> targets = {{"dataset", dataset},
                                                   {"run_file", run_file},
                                                   {"plan_file", plan_file},
                                                   {"setting", setting},
                                                   {"learner_options", learner_options},
                                                   {"checkpoint", checkpoint}};
  return targets;
}

std::vector<std::string> seed_inputs(const std::string& target) {
  std::vector<std::string> seeds;
  if (target == "dataset") {
    const Dataset& d = tiny_task().data;
    const json j = dataset_to_json(d);
    const std::vector<uint8_t> cbor = json::to_cbor(j);
    seeds.push_back(std::string(1, '\0') + j.dump());
    seeds.push_back(std::string(1, '\1') + std::string(cbor.begin(), cbor.end()));
  } else if (target == "run_file") {
    for (const auto& e : fs::recursive_directory_iterator(base_runs()))
      if (e.path().filename().string().rfind("seed_", 0) == 0) seeds.push_back(read_file(e.path().string()));
  } else if (target == "plan_file") {
    seeds.push_back(read_file((base_runs() / "plan.json").string()));
  } else if (target == "setting") {
    const std::vector<std::string> suites = SuiteRegistry::instance().names();
    for (size_t i = 0; i < suites.size(); ++i)
      for (const SettingInfo& s : SuiteRegistry::instance().create(suites[i])->settings())
        seeds.push_back(std::string(1, static_cast<char>(i)) + s.name);
    seeds.push_back(std::string(1, '\0') + "single-map/obstacles/coords:maze=dfs,obstacles=3");
  } else if (target == "learner_options") {
    const std::vector<LearnerRegistry::Entry> learners = LearnerRegistry::instance().entries();
    for (size_t i = 0; i < learners.size(); ++i) {
      seeds.push_back(std::string(1, static_cast<char>(i)));
      if (learners[i].name == "ddt" || learners[i].name == "dcrl")
        seeds.push_back(std::string(1, static_cast<char>(i)) + "lr=0.001\ncritic=ddt\neval_policy=sample\n");
    }
  } else if (target == "checkpoint") {
    static const char* const kFiles[] = {"ckpt/state.json",  "ckpt/actor.pt",     "ckpt/critics.pt",
                                         "ckpt/buffers.bin", "model/config.json", "model/checksums.json"};
    for (int i = 0; i < 6; ++i)
      seeds.push_back(std::string(1, static_cast<char>(i | 8)) + read_file((base_checkpoint() / kFiles[i]).string()));
  }
  return seeds;
}

}  // namespace osil::fuzz
