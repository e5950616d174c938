#!/usr/bin/env bash
# Regenerates what docs/results-vpam.md shows from the committed run files: the leaderboard (between the leaderboard
# markers, exactly as `osil-bench leaderboard results/vpam results/plans/vpam-leaderboard.plan.json --format md` prints it), the paper's Table 8
# beside it (scripts/table8.py, between the table8 markers), the campaign's cost in docs/performance.md (between the
# cost markers, scripts/campaign_cost.py), the figures under docs/figures/leaderboard/, and the HTML
# page (out/leaderboard.html: the same tables with the figures inline; not committed). With --check, changes nothing
# and exits 1 if the page's blocks are not what the run files give.
set -euo pipefail
cd "$(dirname "$0")/.."
page=docs/results-vpam.md
# Each learner's configuration of the campaign (scripts/vpam-leaderboard-plan.sh): the row the paper's is set beside.
rows=(--row ddt=ddt+obstacles-bc --row /no-coords:ddt=ddt --row dcrl=dcrl+critic-ddt)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
./osil-bench leaderboard results/vpam results/plans/vpam-leaderboard.plan.json --format md >"$work/leaderboard"
./osil-bench leaderboard results/vpam results/plans/vpam-leaderboard.plan.json --format json | python3 scripts/table8.py "${rows[@]}" >"$work/table8"
python3 scripts/campaign_cost.py results/plans/vpam-leaderboard.plan.json --md >"$work/cost"
python3 scripts/fill_blocks.py scripts/results-vpam-page.sh "$work" ${1:+"$1"} "$page:leaderboard" "$page:table8" \
  "docs/performance.md:cost"
if [ "${1:-}" != "--check" ]; then
  rm -rf docs/figures/leaderboard
  mkdir -p out
  ./osil-bench leaderboard results/vpam results/plans/vpam-leaderboard.plan.json --format html --figures docs/figures/leaderboard \
    >out/leaderboard.html
  echo "results-vpam-page: $page, docs/figures/leaderboard/, out/leaderboard.html" >&2
fi
