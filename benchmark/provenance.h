// SPDX-License-Identifier: MIT
// Provenance recorded in every run file: code version, machine, libraries, threads.
#pragma once

#include "suites/core/io.h"

namespace osil {

/// {producer{name, version, git_commit, dirty}, context{host, cpu_model, num_cpus, threads, build_type, compiler,
/// libs{...}}}. The git fields come from the source tree the binary was built from, read at run time.
json provenance();
/// The git commit of the source tree ("unknown" outside a git checkout).
std::string git_commit();
/// This machine's host name (the provenance's `host`; campaign claims name it too).
std::string host_name();

}  // namespace osil
