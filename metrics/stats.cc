// SPDX-License-Identifier: MIT
#include "metrics/stats.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "suites/core/rng.h"

namespace osil::metrics {

double mean(const std::vector<double>& x) {
  if (x.empty()) return 0.0;
  return std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
}

double standard_error(const std::vector<double>& x) {
  const size_t n = x.size();
  if (n < 2) return 0.0;
  const double m = mean(x);
  double ss = 0.0;
  for (double v : x) ss += (v - m) * (v - m);
  return std::sqrt(ss / static_cast<double>(n - 1)) / std::sqrt(static_cast<double>(n));
}

double trimmed_mean(std::vector<double> x, double cut) {
  if (x.empty()) return 0.0;
  std::sort(x.begin(), x.end());
  const size_t n = x.size();
  const size_t lo = static_cast<size_t>(cut * static_cast<double>(n));
  const size_t hi = n - lo;
  if (lo >= hi) return 0.0;
  return std::accumulate(x.begin() + static_cast<long>(lo), x.begin() + static_cast<long>(hi), 0.0) /
         static_cast<double>(hi - lo);
}

double iqm(const std::vector<double>& x) { return trimmed_mean(x, 0.25); }

double percentile(std::vector<double> x, double q) {
  if (x.empty()) return 0.0;
  std::sort(x.begin(), x.end());
  const double pos = q / 100.0 * static_cast<double>(x.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  const size_t j = std::min(i + 1, x.size() - 1);
  const double frac = pos - static_cast<double>(i);
  return x[i] + (x[j] - x[i]) * frac;
}

Interval iqm_stratified_bootstrap(const std::vector<std::vector<double>>& runs, const BootstrapDef& def) {
  Interval out;
  std::vector<double> flat;
  for (const auto& task : runs) flat.insert(flat.end(), task.begin(), task.end());
  out.point = iqm(flat);
  if (flat.empty() || def.reps <= 0) {
    out.low = out.high = out.point;
    return out;
  }
  Rng rng(def.seed);
  std::vector<double> stats(static_cast<size_t>(def.reps));
  std::vector<double> sample(flat.size());
  for (int r = 0; r < def.reps; ++r) {
    size_t k = 0;
    for (const auto& task : runs)
      for (size_t i = 0; i < task.size(); ++i) sample[k++] = task[rng.index(task.size())];
    stats[static_cast<size_t>(r)] = iqm(sample);
  }
  const double tail = (1.0 - def.confidence) / 2.0 * 100.0;
  out.low = percentile(stats, tail);
  out.high = percentile(stats, 100.0 - tail);
  return out;
}

Interval seed_demo_bootstrap(const std::vector<std::vector<double>>& rate, const BootstrapDef& def, int reps) {
  Interval out;
  if (rate.empty() || rate[0].empty()) return out;
  const size_t seeds = rate.size(), demos = rate[0].size();
  const auto value = [&](const std::vector<size_t>& s, const std::vector<size_t>& d) {
    double total = 0;
    for (size_t i : s) {
      double sum = 0;
      for (size_t j : d) sum += rate[i][j];
      total += sum / static_cast<double>(d.size());
    }
    return total / static_cast<double>(s.size());
  };
  std::vector<size_t> s(seeds), d(demos);
  std::iota(s.begin(), s.end(), 0);
  std::iota(d.begin(), d.end(), 0);
  out.point = value(s, d);
  if (reps <= 0) {
    out.low = out.high = out.point;
    return out;
  }
  Rng rng(def.seed);
  std::vector<double> stats(static_cast<size_t>(reps));
  for (int r = 0; r < reps; ++r) {
    for (size_t& i : s) i = rng.index(seeds);
    for (size_t& j : d) j = rng.index(demos);
    stats[static_cast<size_t>(r)] = value(s, d);
  }
  const double tail = (1.0 - def.confidence) / 2.0 * 100.0;
  out.low = percentile(stats, tail);
  out.high = percentile(stats, 100.0 - tail);
  return out;
}

}  // namespace osil::metrics
