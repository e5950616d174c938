// SPDX-License-Identifier: MIT
// Trans4OSIL (Dasari & Gupta, CoRL 2020) as the DDT authors ran it: DCRL's transformer actor trained offline by
// behaviour cloning on the training demos' own rows, each demo its own context; no environment interaction.
#pragma once

#include "ddt/ddt_learner.h"

namespace osil::baselines {

class Trans4osilLearner : public ddt::DdtLearner {
 public:
  Trans4osilLearner();
  /// The BC loop, top to bottom in trans4osil.cc. ctx.make_env is called only for learning-curve points.
  void train(const TrainContext& ctx) override;
  json training_summary() const override;

  /// For benchmarks and tests: demos of `length` random steps, then bc_update_once() runs one update exactly as
  /// training does and returns its loss.
  void prepare_synthetic_bc(int n_demos, int length, uint64_t seed);
  double bc_update_once();
  /// The loss of the current actor on a fixed batch: every row of the first demos_per_batch demos (no update).
  double bc_loss_on_first_demos();

  struct BcState;  // opaque
  ~Trans4osilLearner() override;

 private:
  std::unique_ptr<BcState> bc_;
  double last_loss_ = 0;
};

}  // namespace osil::baselines
