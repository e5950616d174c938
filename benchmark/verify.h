// SPDX-License-Identifier: MIT
// `osil-bench verify`: run files that check themselves. For every run file under the given paths: the published
// schema; the metrics recomputed from the episode table; every episode seed recomputed from the protocol; the cell
// id recomputed from the recorded configuration; the dataset regenerated and its checksum compared; and every
// episode's demo found in its split of that dataset, with the demo's world where the run records one. A committed
// number that its own episodes do not support is reported, with the file and the field.
#pragma once

#include <string>
#include <vector>

namespace osil {

struct VerifyOptions {
  std::vector<std::string> paths;  ///< Run files, or folders searched for them (*.json of kind osil-bench-run).
  std::string schema_path;         ///< run.schema.json; empty: the source tree's docs/schema/run.schema.json.
  bool datasets = true;  ///< Regenerate each (suite, setting, seed, scale) dataset once and compare checksums.
};

struct VerifyReport {
  int files = 0;             ///< Run files checked.
  int unversioned = 0;       ///< Of those, files of an older schema version: no schema, and their protocol's datasets.
  int cell_ids_checked = 0;  ///< Of those, the ones whose cell id could be recomputed (see verify.cc).
  int datasets_checked = 0;  ///< Distinct datasets regenerated.
  std::vector<std::string> problems;  ///< "<file>: <what is wrong>"; empty when every file verifies.
};

/// Throws InputError when a path does not exist or the schema cannot be read; a bad run file is a problem in the
/// report, not an exception.
VerifyReport verify_runs(const VerifyOptions& options);

}  // namespace osil
