// SPDX-License-Identifier: MIT
// The stall signal of training rollouts (DdtConfig::stall_end): how long an episode has gone without
// reaching a demo step further along than any it reached before.
#pragma once

namespace osil::ddt {

/// One episode's progress along its demo, read from the nearest demo step of each step's state (the OSIL reward's
/// i*). Waiting in place and limit cycles both keep i* at or below its best so far; a detour around an obstacle
/// passes demo steps beside it, so it advances i* within a few steps.
class ProgressWatch {
 public:
  /// patience: steps in a row without a new furthest step that make a stall (>= 1).
  explicit ProgressWatch(int patience) : patience_(patience) {}

  /// This step's nearest demo step; true when it completes `patience` steps in a row without passing the furthest
  /// step reached before them (the first step always advances).
  bool stalled_after(int nearest) {
    if (nearest > furthest_) {
      furthest_ = nearest;
      since_advance_ = 0;
      return false;
    }
    return ++since_advance_ >= patience_;
  }
  int furthest() const { return furthest_; }

 private:
  int patience_;
  int furthest_ = -1;
  int since_advance_ = 0;
};

}  // namespace osil::ddt
