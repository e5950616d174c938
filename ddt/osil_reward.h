// SPDX-License-Identifier: MIT
// The OSIL reward (paper Eq. 3): a stationary imitation term from the nearest demonstration state, plus the task
// reward rescaled by alpha.
//   W = 1 - min(d(s, s_bar)^2 + d(a, a_bar)^2 / exp(d(s, s_bar)^2), eta),   s_bar = argmin_i d(s, s_i)
//   R = W + alpha * R_task
// Distances are measured in the simulator state of Demo::sim_states (VPAM: the position), as the authors do.
// The authors' code differs (reference notes §4): plain d instead of d^2, exp(-d), a terminal progress bonus
// 20 (i* + 1) / T, task rewards +100 / -20, everything divided by 10. That is the kAuthors variant.
#pragma once

#include <cstddef>
#include <string>

#include "suites/core/demo.h"

namespace osil::ddt {

/// kTaskOnly: alpha R_task (Eq. 3 without W). kTaskAuthors: the task reward on the authors' scale, (goal_reward on
/// success, death_reward on a death, 0 otherwise) / scale, as the DDT authors train their RL baselines (DCRL, CbMRL:
/// `add_bc_reward=False`); no imitation term, no progress bonus.
/// kAuthorsRobot: the authors' Meta-World reward (their ROBOTOSILRewardFunc): with d_a' = exp(-d_s) d_a and
/// m = d_s + d_a', r_il = 1 - min(m, eta) / eta - d_a', the same progress bonus, (r_il + goal_reward on success) /
/// scale with goal_reward 200.
enum class RewardVariant { kPaper, kAuthors, kTaskOnly, kTaskAuthors, kAuthorsRobot };

/// "paper", "authors", "task", "task-authors", "authors-robot"; throws InputError.
RewardVariant parse_reward_variant(const std::string& name);
bool has_imitation_term(RewardVariant v);
std::string to_string(RewardVariant v);

struct OsilRewardDef {
  RewardVariant variant = RewardVariant::kPaper;
  double eta = 2.0;      ///< Clip of the distance penalty.
  double alpha = 100.0;  ///< Task-reward scale: 1 / (c (1 - gamma)) with c = 1, gamma = 0.99 (paper Table 5).
  // kAuthors only:
  double progress_bonus = 20.0;
  /// Whether a time-out pays the progress bonus. The authors' code pays it at every episode end and treats the
  /// time-out as terminal; with truncation bootstrapped (as here), a bonus on time-outs is a reward that recurs in
  /// whatever states the agent waits in, so it pays to wait (docs/ddt-experiments.md, C).
  /// false (`progress_bonus_at=termination`): only success and death pay it.
  bool bonus_on_timeout = true;
  bool pays_bonus(bool terminated, bool truncated) const { return terminated || (truncated && bonus_on_timeout); }
  double goal_reward = 100.0, death_reward = -20.0, scale = 10.0;
};

struct OsilRewardTerms {
  int nearest = 0;         ///< i*, the nearest demo step.
  double state_dist = 0;   ///< d(s, s_bar)
  double action_dist = 0;  ///< d(a, a_bar)
  double imitation = 0;    ///< W (kAuthors: r_il before scaling, bonus included)
  double reward = 0;       ///< The reward stored for learning.
};

/// The reward of taking `action` (act_dim floats, as the policy emitted it) in simulator state `sim`
/// (sim_dim doubles). task_reward is the env's R_omega for this step (+1 success, -1 death, 0 otherwise);
/// terminal_or_end is true when the step ends the episode (success, death or time limit; kAuthors' bonus).
OsilRewardTerms osil_reward(const OsilRewardDef& def, const Demo& demo, size_t sim_dim, size_t act_dim,
                            const double* sim, const float* action, double task_reward, bool terminal_or_end);

}  // namespace osil::ddt
