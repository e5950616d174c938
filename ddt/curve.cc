// SPDX-License-Identifier: MIT
#include "ddt/curve.h"

#include "ddt/imitator.h"
#include "suites/core/rng.h"
#include "suites/core/rollout.h"

namespace osil::ddt {

CurveScores curve_success(const TrainContext& ctx, const Actor& actor, int n, bool sample) {
  std::unique_ptr<Env> env = ctx.make_env();
  const auto run_one = [&](const Demo& d, uint64_t seed) {
    auto im = make_imitator(actor, d, sample);
    // The setting's own start noise and disturbances, as in evaluation.
    return run_episode(*env, {&d, 0, -1, seed, true}, [&](const float* obs, float* a) { im->act(obs, a); }).success;
  };
  const auto rate = [&](const std::vector<const Demo*>& demos, const char* stream) {
    int ok = 0, runs = 0;
    for (int i = 0; i < std::min<int>(n, static_cast<int>(demos.size())); ++i, ++runs)
      ok += run_one(*demos[static_cast<size_t>(i)], derive_seed(ctx.seed, stream, static_cast<uint64_t>(i)));
    return runs ? double(ok) / runs : 0.0;
  };
  CurveScores s;
  s.seen_success = rate(ctx.seen, "curve");
  s.val_success = rate(ctx.val_demo, "curve-val");
  return s;
}

void write_curve_file(const std::string& checkpoint_dir, const json& curve) {
  if (checkpoint_dir.empty()) return;
  std::string lines;
  for (const json& p : curve) lines += p.dump() + "\n";
  write_file_atomic(checkpoint_dir + ".curve.jsonl", lines);
}

}  // namespace osil::ddt
