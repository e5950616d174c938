// SPDX-License-Identifier: MIT
#include "benchmark/claim.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "benchmark/provenance.h"
#include "suites/core/error.h"
#include "suites/core/io.h"

namespace osil {

std::string claim_path(const Cell& c) { return c.path.substr(0, c.path.size() - 5) + ".claim"; }

ClaimHolder read_claim(const std::string& path) {
  ClaimHolder h;
  try {
    const json j = json::parse(read_file(path));
    h.host = j.value("host", "");
    h.pid = j.value("pid", 0L);
  } catch (const std::exception&) {
    h.gone = true;  // written by link() from a complete temporary, so unreadable means not ours to respect
    return h;
  }
  h.gone = h.host == host_name() && h.pid > 0 && ::kill(static_cast<pid_t>(h.pid), 0) != 0 && errno == ESRCH;
  return h;
}

// Claims a cell: link() of a complete temporary file is atomic and fails when the claim exists. A claim whose
// process is gone is moved aside first (rename succeeds for one worker only), then claimed anew.
bool try_claim(const Cell& c, ClaimHolder* holder) {
  const std::string claim = claim_path(c);
  make_dirs(std::filesystem::path(claim).parent_path().string());
  const std::string tmp = claim + ".tmp." + std::to_string(::getpid());
  write_file_atomic(tmp, json{{"host", host_name()}, {"pid", static_cast<long>(::getpid())}}.dump() + "\n");
  bool claimed = false;
  for (int attempt = 0; attempt < 2 && !claimed; ++attempt) {
    if (::link(tmp.c_str(), claim.c_str()) == 0) {
      claimed = true;
      break;
    }
    if (errno != EEXIST) {
      const int err = errno;
      std::remove(tmp.c_str());
      throw InputError("cannot claim '" + claim + "': " + std::strerror(err));
    }
    *holder = read_claim(claim);
    if (!holder->gone) break;
    const std::string aside = claim + ".stale." + std::to_string(::getpid());
    if (::rename(claim.c_str(), aside.c_str()) == 0) std::remove(aside.c_str());
  }
  std::remove(tmp.c_str());
  return claimed;
}

ClaimGuard::~ClaimGuard() {
  if (path.empty()) return;
  const ClaimHolder h = read_claim(path);
  if (h.pid == static_cast<long>(::getpid()) && h.host == host_name()) std::remove(path.c_str());
}

}  // namespace osil
