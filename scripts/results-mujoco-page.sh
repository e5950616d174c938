#!/usr/bin/env bash
# Regenerates what docs/results-mujoco.md shows from the committed run files: the leaderboard (between the
# leaderboard markers, as `osil-bench leaderboard results/gymnasium results/metaworld
# results/plans/mujoco-leaderboard.plan.json --format md` prints it), the paper's Tables 9 and 10 beside it
# (scripts/table_mujoco.py, between the paper-tables markers) and the campaign's cost (scripts/campaign_cost.py);
# then the pictures page (scripts/mujoco-rollout-pictures.sh draws what a newly committed cell adds).
# With --check, changes nothing and exits 1 if the page's blocks are not what the run files give.
set -euo pipefail
cd "$(dirname "$0")/.."
page=docs/results-mujoco.md
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
runs=(results/gymnasium results/metaworld results/plans/mujoco-leaderboard.plan.json)
./osil-bench leaderboard "${runs[@]}" --format md >"$work/leaderboard"
./osil-bench leaderboard "${runs[@]}" --format json | python3 scripts/table_mujoco.py >"$work/paper-tables"
python3 scripts/campaign_cost.py results/plans/mujoco-leaderboard.plan.json --md >"$work/cost"
python3 scripts/fill_blocks.py scripts/results-mujoco-page.sh "$work" ${1:+"$1"} "$page:paper-tables" \
  "$page:leaderboard" "$page:cost"
scripts/mujoco-rollout-pictures.sh ${1:+"$1"}
