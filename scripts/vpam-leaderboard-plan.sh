#!/usr/bin/env bash
# Writes the VPAM leaderboard campaign's plan (docs/results-vpam.md): every learner on all eight settings at the quick
# budget, 3 seeds, one configuration per learner (chosen on val: results/config-choices/, docs/results-vpam.md), plus
# the labelled extra rows. Run its missing cells with:
#   ./osil-bench run --plan results/plans/vpam-leaderboard.plan.json --jobs 2
# and see what is still missing with:
#   ./osil-bench leaderboard results/vpam results/plans/vpam-leaderboard.plan.json --format md
set -euo pipefail
cd "$(dirname "$0")/.."
plan=results/plans/vpam-leaderboard.plan.json
rm -f "$plan"
add() { ./osil-bench plan --suite vpam --out results --seeds 3 --write "$plan" "$@"; }

add --learner replay --budget quick \
  --description "The VPAM leaderboard: ddt, dcrl, cbmrl, trans4osil, replay and match on all eight settings at the quick budget, 3 seeds, one configuration per learner chosen on val (docs/results-vpam.md); extra rows labelled by variant and budget. Written by scripts/vpam-leaderboard-plan.sh."
add --learner match --budget quick
# The configurations chosen on val (docs/results-vpam.md, "How each configuration was chosen").
# DDT's recipe needs the agent's position (its attention prior and its nearest-step cloning): the four settings with
# coordinates. Without coordinates DDT runs its quick preset (the recipe without its position-based parts scored lower
# on val).
add --learner ddt --budget quick --variant obstacles-bc --learner-option recipe=obstacles-bc \
  --setting single-map/no-obstacles/coords --setting single-map/obstacles/coords \
  --setting multi-map/no-obstacles/coords --setting multi-map/obstacles/coords
add --learner ddt --budget quick \
  --setting single-map/no-obstacles/no-coords --setting single-map/obstacles/no-coords \
  --setting multi-map/no-obstacles/no-coords --setting multi-map/obstacles/no-coords
add --learner dcrl --budget quick --variant critic-ddt --learner-option critic=ddt
add --learner cbmrl --budget quick
add --learner trans4osil --budget quick
# Extra, labelled rows: DDT's quick preset where it was first run, and its obstacle recipe at the standard budget on the setting it was built for.
add --learner ddt --budget standard --variant obstacles-bc --learner-option recipe=obstacles-bc \
  --setting single-map/obstacles/coords
add --learner ddt --budget quick --setting single-map/no-obstacles/coords
echo "osil-bench: wrote $plan" >&2
