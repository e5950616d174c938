// SPDX-License-Identifier: MIT
#include "ddt/osil_reward.h"

#include <cmath>

#include "suites/core/error.h"

namespace osil::ddt {

RewardVariant parse_reward_variant(const std::string& name) {
  if (name == "paper") return RewardVariant::kPaper;
  if (name == "authors") return RewardVariant::kAuthors;
  if (name == "task") return RewardVariant::kTaskOnly;
  if (name == "task-authors") return RewardVariant::kTaskAuthors;
  if (name == "authors-robot") return RewardVariant::kAuthorsRobot;
  throw InputError("unknown reward '" + name + "'; expected one of: paper, authors, task, task-authors, authors-robot");
}

bool has_imitation_term(RewardVariant v) {
  return v == RewardVariant::kPaper || v == RewardVariant::kAuthors || v == RewardVariant::kAuthorsRobot;
}

std::string to_string(RewardVariant v) {
  switch (v) {
    case RewardVariant::kPaper:
      return "paper";
    case RewardVariant::kAuthors:
      return "authors";
    case RewardVariant::kTaskAuthors:
      return "task-authors";
    case RewardVariant::kAuthorsRobot:
      return "authors-robot";
    default:
      return "task";
  }
}

OsilRewardTerms osil_reward(const OsilRewardDef& def, const Demo& demo, size_t sim_dim, size_t act_dim,
                            const double* sim, const float* action, double task_reward, bool terminal_or_end) {
  OsilRewardTerms out;
  if (def.variant == RewardVariant::kTaskOnly) {
    out.reward = def.alpha * task_reward;
    return out;
  }
  if (def.variant == RewardVariant::kTaskAuthors) {
    double unused = 0;
    out.nearest = demo.nearest_sim_step(sim, sim_dim, &unused);  // for the training log only: rewards nothing
    const double task = task_reward > 0 ? def.goal_reward : task_reward < 0 ? def.death_reward : 0.0;
    out.reward = task / def.scale;
    return out;
  }
  double best = 0;
  out.nearest = demo.nearest_sim_step(sim, sim_dim, &best);
  const float* a_bar = demo.action(out.nearest, act_dim);
  double da2 = 0;
  for (size_t k = 0; k < act_dim; ++k) da2 += (action[k] - a_bar[k]) * (action[k] - a_bar[k]);
  out.state_dist = std::sqrt(best);
  out.action_dist = std::sqrt(da2);
  if (def.variant == RewardVariant::kPaper) {
    out.imitation = 1.0 - std::min(best + da2 / std::exp(best), def.eta);
    out.reward = out.imitation + def.alpha * task_reward;
  } else {
    const double weighted_action = std::exp(-out.state_dist) * out.action_dist;  // d_a'
    const double m = out.state_dist + weighted_action;
    out.imitation = def.variant == RewardVariant::kAuthorsRobot ? 1.0 - std::min(m, def.eta) / def.eta - weighted_action
                                                                : 1.0 - std::min(m, def.eta);
    if (terminal_or_end && m <= def.eta) out.imitation += def.progress_bonus * (out.nearest + 1) / demo.length;
    const double task = task_reward > 0 ? def.goal_reward : task_reward < 0 ? def.death_reward : 0.0;
    out.reward = (out.imitation + task) / def.scale;
  }
  return out;
}

}  // namespace osil::ddt
