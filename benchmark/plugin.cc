// SPDX-License-Identifier: MIT
#include <dlfcn.h>

#include "benchmark/learner.h"
#include "suites/core/error.h"

namespace osil {

void load_plugin(const std::string& path) {
  // RTLD_NOW: unresolved symbols fail here with a message, not later with a crash.
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw InputError("cannot load plugin '" + path + "': " + ::dlerror());
  using AbiFn = int (*)();
  using RegisterFn = void (*)(LearnerRegistry*);
  auto abi = reinterpret_cast<AbiFn>(::dlsym(handle, "osil_plugin_abi"));
  auto reg = reinterpret_cast<RegisterFn>(::dlsym(handle, "osil_register_plugin"));
  if (!abi || !reg)
    throw InputError("plugin '" + path +
                     "' does not export osil_plugin_abi and osil_register_plugin (use OSIL_DEFINE_PLUGIN)");
  if (abi() != kPluginAbiVersion)
    throw InputError("plugin '" + path + "' was built for plugin ABI " + std::to_string(abi()) +
                     "; this osil-bench has ABI " + std::to_string(kPluginAbiVersion) + ": rebuild it");
  reg(&LearnerRegistry::instance());  // the library stays loaded for the life of the process
}

}  // namespace osil
