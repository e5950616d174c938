#!/usr/bin/env bash
# Writes the MuJoCo campaign's plan (docs/results-mujoco.md): every learner on the twelve settings of the gymnasium
# and metaworld suites at the quick budget, 3 seeds, one configuration per learner (docs/results-mujoco.md, "How each
# configuration was chosen"). Run its missing cells with:
#   ./osil-bench run --plan results/plans/mujoco-leaderboard.plan.json --jobs 2
# and see what is still missing with:
#   ./osil-bench leaderboard results/gymnasium results/metaworld results/plans/mujoco-leaderboard.plan.json --format md
set -euo pipefail
cd "$(dirname "$0")/.."
plan=results/plans/mujoco-leaderboard.plan.json
rm -f "$plan"
first=1
for suite in gymnasium metaworld; do
  add() { ./osil-bench plan --suite "$suite" --out results --seeds 3 --budget quick --write "$plan" "$@"; }
  if [ "$first" = 1 ]; then
    add --learner replay \
      --description "The MuJoCo leaderboard: ddt, dcrl, cbmrl, trans4osil, replay and match on the twelve gymnasium and metaworld settings at the quick budget, 3 seeds, one configuration per learner (docs/results-mujoco.md). Written by scripts/mujoco-leaderboard-plan.sh."
    first=0
  else
    add --learner replay
  fi
  add --learner match
  # DDT with the MuJoCo suites' robotics reward (its domain preset), the authors' 10% of disturbed training episodes,
  # the progress bonus paid on termination only and the actor of the best val_demo curve point kept, all chosen on
  # val (reacher/no-disturbance, shelf-place/disturbance, sweep and peg-insert-side, docs/results-mujoco.md); the RL
  # baselines' task reward on the same scale.
  add --learner ddt --variant disturbed-10-bonus-at-termination-keep-best-val --learner-option disturbed_episodes=0.1 \
    --learner-option progress_bonus_at=termination --learner-option keep=best-val
  add --learner dcrl --variant critic-ddt --learner-option critic=ddt
  add --learner cbmrl
  add --learner trans4osil
done
echo "osil-bench: wrote $plan" >&2
