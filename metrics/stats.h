// SPDX-License-Identifier: MIT
// Statistics over seeds: mean and standard error (as the paper reports) and rliable's interquartile mean with a
// stratified-bootstrap percentile confidence interval (Agarwal et al., NeurIPS 2021).
#pragma once

#include <cstdint>
#include <vector>

namespace osil::metrics {

double mean(const std::vector<double>& x);
/// Sample standard deviation (n - 1) over sqrt(n); 0 for fewer than two values.
double standard_error(const std::vector<double>& x);
/// scipy.stats.trim_mean: drops int(cut * n) values from each end of the sorted sample.
double trimmed_mean(std::vector<double> x, double cut);
/// Interquartile mean: trimmed_mean(x, 0.25).
double iqm(const std::vector<double>& x);
/// numpy.percentile with linear interpolation; q in [0, 100].
double percentile(std::vector<double> x, double q);

struct BootstrapDef {
  int reps = 50000;
  int seed_demo_reps = 5000;  ///< Reps of the seed x demo bootstrap (each costs seeds x demos).
  double confidence = 0.95;
  uint64_t seed = 0;
};

struct Interval {
  double point = 0, low = 0, high = 0;
};

/// IQM over all runs of all tasks, with a CI from resampling runs with replacement within each task.
/// runs[task] holds that task's per-run scores.
Interval iqm_stratified_bootstrap(const std::vector<std::vector<double>>& runs, const BootstrapDef& def);

/// The mean over seeds of a split's success rate, with a percentile CI that resamples both the seeds and the
/// split's demos (with replacement, independently): a split of 20 demos is a small sample of tasks, which a CI over
/// seeds alone leaves out. rate[seed][demo] is that seed's success rate on that demo; every seed covers the same
/// demos. `reps` replaces def.reps (each rep costs seeds x demos).
Interval seed_demo_bootstrap(const std::vector<std::vector<double>>& rate, const BootstrapDef& def, int reps);

}  // namespace osil::metrics
