#!/usr/bin/env bash
# Regenerates what docs/results-manipulation.md shows from the committed run files: the leaderboard (between the
# leaderboard markers, as `osil-bench leaderboard results/manipulation
# results/plans/manipulation-leaderboard.plan.json --format md` prints it), the paper's Table 10 beside it with the
# multi-task runs per task (scripts/table_manipulation.py, between the paper-tables markers) and the campaign's cost
# (scripts/campaign_cost.py). With --check, changes nothing and exits 1 if the page's blocks are not what the run
# files give.
set -euo pipefail
cd "$(dirname "$0")/.."
page=docs/results-manipulation.md
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
runs=(results/manipulation results/plans/manipulation-leaderboard.plan.json)
./osil-bench leaderboard "${runs[@]}" --format md >"$work/leaderboard"
./osil-bench leaderboard "${runs[@]}" --format json | python3 scripts/table_manipulation.py --runs results >"$work/paper-tables"
python3 scripts/campaign_cost.py results/plans/manipulation-leaderboard.plan.json --md >"$work/cost"
python3 scripts/fill_blocks.py scripts/results-manipulation-page.sh "$work" ${1:+"$1"} "$page:paper-tables" \
  "$page:leaderboard" "$page:cost"
