// SPDX-License-Identifier: MIT
#include "suites/mujoco/mj_model.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>

#include "suites/core/error.h"
#include "suites/core/io.h"

namespace osil::mujoco {

std::string assets_dir() {
  if (const char* env = std::getenv("OSIL_MUJOCO_ASSETS"); env && *env) return env;
  return data_path("mujoco-assets", OSIL_MUJOCO_ASSETS_DIR);  // an installed copy, else the source tree's
}

namespace {

// MuJoCo's default warning handler appends to MUJOCO_LOG.TXT in the working folder and prints to stdout, which a
// run's JSON output may be. Its warnings go to stderr instead, the first few of a process only: the env flags the
// episodes they concern (StepInfo::unstable), so a long training that meets many is not drowned in them.
constexpr int kWarningsPrinted = 5;

void print_warning(const char* message) {
  static std::atomic<int> count{0};
  const int n = ++count;
  if (n <= kWarningsPrinted) std::fprintf(stderr, "osil-bench: MuJoCo warning: %s\n", message);
  if (n == kWarningsPrinted)
    std::fprintf(stderr, "osil-bench: further MuJoCo warnings are not printed; run files flag unstable episodes\n");
}

void route_mujoco_warnings() {
  static std::once_flag once;
  std::call_once(once, [] { mju_user_warning = print_warning; });
}

}  // namespace

ModelPtr load_model_file(const std::string& path) {
  route_mujoco_warnings();
  if (!std::filesystem::is_regular_file(path)) throw InputError("MuJoCo model '" + path + "' does not exist");
  char error[1024] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (!m) throw InputError("MuJoCo model '" + path + "' cannot be loaded: " + std::string(error));
  return ModelPtr(m, [](const mjModel* p) { mj_deleteModel(const_cast<mjModel*>(p)); });
}

ModelPtr bundled_model(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, ModelPtr> cache;
  std::lock_guard<std::mutex> lock(mutex);
  ModelPtr& m = cache[name];
  if (!m) m = load_model_file((std::filesystem::path(assets_dir()) / (name + ".xml")).string());
  return m;
}

int object_id(const mjModel& m, mjtObj type, const char* name) {
  const int id = mj_name2id(&m, type, name);
  if (id < 0)  // names[0] is the model's own name, <mujoco model="...">
    throw InputError(std::string("MuJoCo model '") + m.names + "' has no " + mju_type2Str(type) + " named '" + name +
                     "'");
  return id;
}

std::unique_ptr<mjData, void (*)(mjData*)> make_data(const mjModel& model) {
  return {mj_makeData(&model), mj_deleteData};
}

}  // namespace osil::mujoco
