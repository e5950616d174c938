// SPDX-License-Identifier: MIT
// The VPAM suite: the eight settings of the paper, the expert's datasets and the env factory.
#pragma once

#include "suites/core/suite.h"
#include "suites/vpam/vpam_env.h"

namespace osil::vpam {

/// Demos of one map to goals whose shortest path from the centre has a length in the config's range: all of them
/// (max_demos < 0, in lattice order), or max_demos of them picked at random with pick_seed.
std::vector<Demo> expert_demos(const VpamConfig& config, const std::vector<Segment>& walls, int map_index,
                               uint64_t pick_seed = 0, int max_demos = -1);
/// The dataset of a setting. Deterministic in (config's dataset fields, seed, scale).
Dataset generate_dataset(const VpamConfig& config, uint64_t seed, const std::string& scale);

class VpamSuite : public Suite {
 public:
  std::string name() const override { return "vpam"; }
  std::string description() const override;
  std::vector<SettingInfo> settings() const override;
  json success_definition() const override;
  json setting_config(const std::string& setting) const override { return parse_setting(setting).to_json(); }
  Dataset generate_dataset(const std::string& setting, uint64_t seed, const std::string& scale) const override;
  void validate_dataset(const Dataset& d, const std::string& setting) const override;
  std::unique_ptr<Env> make_env(const std::string& setting, const Dataset& d) const override;
};

}  // namespace osil::vpam
