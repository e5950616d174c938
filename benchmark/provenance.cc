// SPDX-License-Identifier: MIT
#include "benchmark/provenance.h"

#include <box2d/b2_common.h>
#include <cairo.h>
#include <fcl/config.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>

#include "osil_build_info.h"

namespace osil {
namespace {

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const size_t c = line.find(':');
      return c == std::string::npos ? line : line.substr(c + 2);
    }
  return "unknown";
}

}  // namespace

namespace {

// The source tree this binary was built from (benchmark/cmake/build_info.cmake writes it at every build). Reading the
// checkout at run time instead would credit a long run to whatever the tree became while it trained, and a binary
// copied aside to keep a campaign stable to the checkout's newer commit.
struct TreeState {
  std::string commit = OSIL_BUILD_COMMIT;
  bool dirty = OSIL_BUILD_DIRTY;
};

const TreeState& tree_state() {
  static const TreeState state;
  return state;
}

}  // namespace

std::string git_commit() { return tree_state().commit; }

std::string host_name() {
  char host[256] = {0};
  ::gethostname(host, sizeof host - 1);
  return host;
}

json provenance() {
  const std::string host = host_name();
  const TreeState& tree = tree_state();
  return {{"producer",
           {{"name", "osil-bench"}, {"version", OSIL_VERSION}, {"git_commit", tree.commit}, {"dirty", tree.dirty}}},
          {"context",
           {{"host", host},
            {"cpu_model", cpu_model()},
            {"num_cpus", std::thread::hardware_concurrency()},
            {"threads", 1},
            {"build_type", OSIL_BUILD_TYPE},
            {"compiler", std::string("g++ ") + __VERSION__},
            {"libs",
             {{"box2d", std::to_string(b2_version.major) + "." + std::to_string(b2_version.minor) + "." +
                            std::to_string(b2_version.revision)},
              {"fcl", FCL_VERSION},
              {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                                    std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                                    std::to_string(NLOHMANN_JSON_VERSION_PATCH)},
              {"cairo", cairo_version_string()}}}}}};
}

}  // namespace osil
