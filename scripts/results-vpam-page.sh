#!/usr/bin/env bash
# Regenerates what docs/results-vpam.md shows from the committed run files: the leaderboard (between the leaderboard
# markers, exactly as `osil-bench leaderboard results/vpam results/plans --format md` prints it), the paper's Table 8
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
./osil-bench leaderboard results/vpam results/plans --format md >"$work/leaderboard"
./osil-bench leaderboard results/vpam results/plans --format json | python3 scripts/table8.py "${rows[@]}" >"$work/table8"
python3 scripts/campaign_cost.py results/plans/vpam-leaderboard.plan.json --md >"$work/cost"
python3 - "$work" "${1:-}" "$page:leaderboard" "$page:table8" "docs/performance.md:cost" <<'EOF'
import os
import sys
work, mode = sys.argv[1:3]
failed = False
for target in sys.argv[3:]:
    page, block = target.rsplit(":", 1)
    text = open(page).read()
    begin, end = f"<!-- {block}:begin (scripts/results-vpam-page.sh) -->", f"<!-- {block}:end -->"
    if begin not in text or end not in text:
        sys.exit(f"{page}: no '{begin}' ... '{end}' block")
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    new = head + begin + "\n\n" + open(os.path.join(work, block)).read().rstrip("\n") + "\n\n" + end + tail
    if mode == "--check":
        if new != text:
            print(f"{page}: its {block} block differs from what the run files give (run scripts/results-vpam-page.sh)")
            failed = True
    else:
        open(page + ".tmp", "w").write(new)
        os.replace(page + ".tmp", page)
if mode == "--check":
    sys.exit(1 if failed else 0)
EOF
if [ "${1:-}" != "--check" ]; then
  rm -rf docs/figures/leaderboard
  mkdir -p out
  ./osil-bench leaderboard results/vpam results/plans --format html --figures docs/figures/leaderboard \
    >out/leaderboard.html
  echo "results-vpam-page: $page, docs/figures/leaderboard/, out/leaderboard.html" >&2
fi
