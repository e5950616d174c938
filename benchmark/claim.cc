// SPDX-License-Identifier: MIT
#include "benchmark/claim.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "benchmark/provenance.h"
#include "suites/core/error.h"
#include "suites/core/io.h"

namespace osil {

namespace {
std::string env_or_empty(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

std::string first_line(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}
}  // namespace

std::string boot_id() { return first_line("/proc/sys/kernel/random/boot_id"); }

long process_start_ticks(long pid) {
  // Field 22 of /proc/<pid>/stat, counted after the command name's closing parenthesis (a name may hold spaces).
  const std::string stat = first_line("/proc/" + std::to_string(pid) + "/stat");
  const std::size_t close = stat.rfind(')');
  if (close == std::string::npos) return -1;
  std::istringstream fields(stat.substr(close + 1));
  std::string field;
  for (int i = 3; i <= 22; ++i)
    if (!(fields >> field)) return -1;
  try {
    return std::stol(field);
  } catch (const std::exception&) {
    return -1;
  }
}

std::string claim_task() {
  std::string task = env_or_empty("OSIL_TASK_ID");
  if (task.empty()) {
    if (!env_or_empty("SLURM_ARRAY_JOB_ID").empty() && !env_or_empty("SLURM_ARRAY_TASK_ID").empty())
      task = "slurm:" + env_or_empty("SLURM_ARRAY_JOB_ID") + "_" + env_or_empty("SLURM_ARRAY_TASK_ID");
    else if (!env_or_empty("SLURM_JOB_ID").empty())
      task = "slurm:" + env_or_empty("SLURM_JOB_ID");
    else
      return "";
    // Several processes of one job (srun steps and ranks) are several tasks.
    if (!env_or_empty("SLURM_STEP_ID").empty()) task += ".step" + env_or_empty("SLURM_STEP_ID");
    if (!env_or_empty("SLURM_PROCID").empty()) task += ".proc" + env_or_empty("SLURM_PROCID");
  }
  const std::string worker = env_or_empty("OSIL_WORKER_INDEX");
  return worker.empty() ? task : task + "/worker " + worker;
}

std::string claim_path(const Cell& c) { return c.path.substr(0, c.path.size() - 5) + ".claim"; }

ClaimHolder read_claim(const std::string& path) {
  ClaimHolder h;
  try {
    const json j = json::parse(read_file(path));
    h.host = j.value("host", "");
    h.pid = j.value("pid", 0L);
    h.task = j.value("task", "");
    h.boot = j.value("boot", "");
    h.start = j.value("start", -1L);
  } catch (const std::exception&) {
    h.gone = true;  // written by link() from a complete temporary, so unreadable means not ours to respect
    return h;
  }
  if (h.host == host_name()) {
    // A claim from before a reboot, or whose pid now names a process started later, is a dead holder's: pids are
    // reused, and VMs of one kind often share a host name. Claims without these fields are judged by the pid alone.
    const std::string boot = boot_id();
    if (!h.boot.empty() && !boot.empty() && h.boot != boot) {
      h.gone = true;
    } else {
      h.gone = h.pid > 0 && ::kill(static_cast<pid_t>(h.pid), 0) != 0 && errno == ESRCH;
      if (!h.gone && h.pid > 0 && h.start >= 0) {
        const long now = process_start_ticks(h.pid);
        h.gone = now >= 0 && now != h.start;
      }
    }
  } else {
    // Another node: its pids mean nothing here. Our own task's claim there is its killed, requeued incarnation's.
    h.gone = !h.task.empty() && h.task == claim_task();
  }
  return h;
}

// Claims a cell: link() of a complete temporary file is atomic and fails when the claim exists. A claim whose
// process is gone is moved aside first (rename succeeds for one worker only), then claimed anew.
bool try_claim(const Cell& c, ClaimHolder* holder) {
  const std::string claim = claim_path(c);
  make_dirs(std::filesystem::path(claim).parent_path().string());
  // Host and pid: on a folder shared by several nodes, two of them may run a worker with the same pid.
  const std::string tmp = claim + ".tmp." + host_name() + "." + std::to_string(::getpid());
  json mine{{"host", host_name()}, {"pid", static_cast<long>(::getpid())}};
  if (const std::string task = claim_task(); !task.empty()) mine["task"] = task;
  if (const std::string boot = boot_id(); !boot.empty()) mine["boot"] = boot;
  if (const long start = process_start_ticks(::getpid()); start >= 0) mine["start"] = start;
  write_file_atomic(tmp, mine.dump() + "\n");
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
