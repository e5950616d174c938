#!/usr/bin/env bash
# Writes the manipulation campaign's plan (docs/results-manipulation.md): every learner on the four settings of the
# manipulation suite (grasp, stack, collect, multi-task) at the quick budget, 3 seeds, one configuration per learner
# (the MuJoCo suites' choices, docs/results-mujoco.md). Run its missing cells with:
#   ./osil-bench run --plan results/plans/manipulation-leaderboard.plan.json --jobs 2
# and see what is still missing with:
#   ./osil-bench leaderboard results/manipulation results/plans/manipulation-leaderboard.plan.json --format md
set -euo pipefail
cd "$(dirname "$0")/.."
plan=results/plans/manipulation-leaderboard.plan.json
rm -f "$plan"
add() { ./osil-bench plan --suite manipulation --out results --seeds 3 --budget quick --write "$plan" "$@"; }
add --learner replay \
  --description "The manipulation leaderboard: ddt, dcrl, cbmrl, trans4osil, replay and match on grasp, stack, collect and multi-task at the quick budget, 3 seeds, one configuration per learner (docs/results-manipulation.md). Written by scripts/manipulation-leaderboard-plan.sh."
add --learner match
# DDT with the desk tasks' reward (its "manipulation" domain preset), the progress bonus paid on termination only,
# chosen on grasp's val_demo (docs/results-manipulation.md), and the actor of the best val_demo curve point kept, as
# the MuJoCo screen chose (docs/results-mujoco.md); the RL baselines' task reward on that scale.
add --learner ddt --variant bonus-at-termination-keep-best-val --learner-option progress_bonus_at=termination \
  --learner-option keep=best-val
add --learner dcrl --variant critic-ddt --learner-option critic=ddt
add --learner cbmrl
add --learner trans4osil
echo "osil-bench: wrote $plan" >&2
