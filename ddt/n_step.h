// SPDX-License-Identifier: MIT
// n-step returns for the replay buffers (DdtConfig::n_step): one episode's queue of steps still collecting rewards.
#pragma once

#include <cmath>
#include <cstddef>
#include <deque>
#include <vector>

namespace osil::ddt {

/// A row leaves the queue as (s_t, a_t, R, s_{t+k}, stored_terminal) with R = sum_{i<k} gamma^i r_{t+i}, k = n once
/// n rewards are in, or fewer at the episode's end. The replay rows keep SAC's one-step layout: the critic target
/// is y = R + gamma (1 - stored_terminal) X, so a k-step row stores 1 - gamma^(k-1) (0 for k = 1) and a row that
/// ends in a terminal state stores 1. With n = 1 this is exactly the one-step transition.
class NStepQueue {
 public:
  NStepQueue(int n, double gamma, size_t obs_dim, size_t act_dim) : n_(n), gamma_(gamma), od_(obs_dim), ad_(act_dim) {}

  /// One env step: obs and action before it, its reward, the next observation, whether the episode ended and
  /// whether that end is stored as terminal. Calls emit(obs, action, R, next_obs, stored_terminal) per finished row,
  /// oldest first.
  template <typename Emit>
  void step(const float* obs, const float* action, double reward, const float* next_obs, bool end, bool terminal,
            Emit&& emit) {
    if (n_ == 1) {  // the default: the one-step row, without queueing copies on the rollouts' hot path
      emit(obs, action, static_cast<float>(reward), next_obs, terminal && end ? 1.0f : 0.0f);
      return;
    }
    queue_.push_back({std::vector<float>(obs, obs + od_), std::vector<float>(action, action + ad_), 0.0, 0});
    for (Pending& p : queue_) p.ret += std::pow(gamma_, p.k++) * reward;
    while (!queue_.empty() && (end || queue_.front().k == n_)) {
      const Pending& p = queue_.front();
      const double stored = terminal && end ? 1.0 : 1.0 - std::pow(gamma_, p.k - 1);
      emit(p.obs.data(), p.act.data(), static_cast<float>(p.ret), next_obs, static_cast<float>(stored));
      queue_.pop_front();
    }
  }

 private:
  struct Pending {
    std::vector<float> obs, act;
    double ret;
    int k;  ///< Rewards collected so far.
  };
  int n_;
  double gamma_;
  size_t od_, ad_;
  std::deque<Pending> queue_;
};

}  // namespace osil::ddt
