// SPDX-License-Identifier: MIT
#include "suites/mujoco/mj_model.h"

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

ModelPtr load_model_file(const std::string& path) {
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
