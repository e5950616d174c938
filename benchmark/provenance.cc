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

namespace osil {
namespace {

std::string shell(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return out;
  std::array<char, 256> buf;
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  ::pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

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

// The source tree as it was when this process first asked (plan time, at launch): a long run must not record the
// commit or dirty state of edits made while it trained.
struct TreeState {
  std::string commit;
  bool dirty = false;
};

const TreeState& tree_state() {
  static const TreeState state = [] {
    TreeState t;
    t.commit = shell("git -C '" OSIL_SOURCE_DIR "' rev-parse HEAD 2>/dev/null");
    if (t.commit.empty()) t.commit = "unknown";
    // Dirty means the code differs from the commit: changes under results/ (run outputs) do not count.
    t.dirty = !shell("git -C '" OSIL_SOURCE_DIR
                     "' status --porcelain --untracked-files=no -- . ':(exclude)results' 2>/dev/null")
                   .empty();
    return t;
  }();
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
