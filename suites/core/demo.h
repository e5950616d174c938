// SPDX-License-Identifier: MIT
// Demonstrations and datasets. A Demo is one expert trajectory of one task variant; a Dataset is a set of demos
// with named splits, generated deterministically by a suite's expert from a seed.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "suites/core/io.h"

namespace osil {

/// The task variant omega: what stays the same between the demonstration and deployment.
/// `world` indexes Dataset::worlds (VPAM: the map); `params` are suite-defined (VPAM: goal x, y in world units).
struct TaskVariant {
  int world = 0;
  std::vector<double> params;
};

struct Demo {
  int id = 0;  ///< Index in Dataset::demos.
  TaskVariant variant;
  int length = 0;                  ///< T, number of (state, action) pairs.
  std::vector<float> states;       ///< T x obs_dim, in the setting's observation layout.
  std::vector<float> actions;      ///< T x act_dim.
  std::vector<double> sim_states;  ///< T x sim_dim: the OSIL reward's matching space per step (VPAM: x, y).
  /// T x full_state_dim: everything needed to restore the simulator at each step, for replay and for starting an
  /// episode at a demo step (MuJoCo: time, qpos, qvel, act, mocap, warm start); empty where the env needs none.
  std::vector<double> full_states;
  const float* state(int t, size_t obs_dim) const { return states.data() + static_cast<size_t>(t) * obs_dim; }
  const float* action(int t, size_t act_dim) const { return actions.data() + static_cast<size_t>(t) * act_dim; }
  /// The step whose sim state is nearest to `sim` (squared L2 over sim_dim; the first on ties) — the OSIL reward's
  /// i* — and, if asked, that squared distance.
  int nearest_sim_step(const double* sim, size_t sim_dim, double* dist2 = nullptr) const {
    double best = std::numeric_limits<double>::infinity();
    int nearest = 0;
    for (int t = 0; t < length; ++t) {
      const double* s = sim_states.data() + static_cast<size_t>(t) * sim_dim;
      double d2 = 0;
      for (size_t k = 0; k < sim_dim; ++k) d2 += (sim[k] - s[k]) * (sim[k] - s[k]);
      if (d2 < best) best = d2, nearest = t;
    }
    if (dist2) *dist2 = best;
    return nearest;
  }
};

/// The split names, in display order. `seen` trains; the validation splits (`val_demo`, `val_map`) stand for the
/// test splits (`new_demo`, `new_map`) and are the only held-out demos a learner may use while training or while
/// its configuration is chosen; the test splits are scored once a configuration is fixed (docs/protocol.md).
inline const std::vector<std::string>& split_names() {
  static const std::vector<std::string> names = {"seen", "val_demo", "val_map", "new_demo", "new_map"};
  return names;
}
/// The held-out splits a learner may see (validation), and those it never sees (test).
inline bool is_val_split(const std::string& name) { return name == "val_demo" || name == "val_map"; }
inline bool is_test_split(const std::string& name) { return name == "new_demo" || name == "new_map"; }
/// What a split is for: "train", "val" or "test".
inline const char* split_role(const std::string& name) {
  return is_test_split(name) ? "test" : is_val_split(name) ? "val" : "train";
}

struct Dataset {
  static constexpr int kFormatVersion = 1;
  std::string suite;
  std::string setting;
  uint64_t seed = 0;
  std::string scale = "full";  ///< "full" or "smoke".
  std::string expert;          ///< Name of the expert that produced the demos.
  int expert_version = 1;
  size_t obs_dim = 0, act_dim = 0, sim_dim = 0;
  size_t full_state_dim = 0;  ///< 0: the demos carry no full simulator states (VPAM).
  json generator;             ///< Suite-defined generator configuration (recorded for provenance).
  json worlds;                ///< Suite-defined array of worlds (VPAM: maps as wall segments).
  std::vector<Demo> demos;
  std::map<std::string, std::vector<int>> splits;  ///< Split name -> demo ids.

  /// Demos of a split (empty when the split does not exist in this dataset).
  std::vector<const Demo*> split(const std::string& name) const;
};

/// Canonical JSON form (with a checksum of the content); from_json validates structure, sizes and checksum,
/// throwing InputError that names `source` and the offending field.
json dataset_to_json(const Dataset& d);
Dataset dataset_from_json(const json& j, const std::string& source);
/// Content checksum (FNV-1a 64 over the canonical dump without the checksum field), as 16 hex digits.
std::string dataset_checksum(const json& j_without_checksum);

void save_dataset(const Dataset& d, const std::string& path);
Dataset load_dataset(const std::string& path);

}  // namespace osil
