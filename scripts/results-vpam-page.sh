#!/usr/bin/env bash
# Regenerates what docs/results-vpam.md shows from the committed run files: the leaderboard (between the leaderboard
# markers, exactly as `osil-bench leaderboard results/vpam results/plans --format md` prints it), the paper's Table 8
# beside it (scripts/table8.py, between the table8 markers), the figures under docs/figures/leaderboard/, and the HTML
# page (out/leaderboard.html: the same tables with the figures inline; not committed). With --check, changes nothing
# and exits 1 if the page's blocks are not what the run files give.
set -euo pipefail
cd "$(dirname "$0")/.."
page=docs/results-vpam.md
# Each learner's configuration of the campaign (scripts/vpam-leaderboard-plan.sh): the row the paper's is set beside.
rows=(--row ddt=ddt+obstacles-bc)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
./osil-bench leaderboard results/vpam results/plans --format md >"$work/leaderboard"
./osil-bench leaderboard results/vpam results/plans --format json | python3 scripts/table8.py "${rows[@]}" >"$work/table8"
python3 - "$page" "$work" "${1:-}" <<'EOF'
import os
import sys
page, work, mode = sys.argv[1:4]
text = open(page).read()
new = text
for block in ("leaderboard", "table8"):
    begin, end = f"<!-- {block}:begin (scripts/results-vpam-page.sh) -->", f"<!-- {block}:end -->"
    if begin not in new or end not in new:
        sys.exit(f"{page}: no '{begin}' ... '{end}' block")
    head, rest = new.split(begin, 1)
    _, tail = rest.split(end, 1)
    new = head + begin + "\n\n" + open(os.path.join(work, block)).read().rstrip("\n") + "\n\n" + end + tail
if mode == "--check":
    if new != text:
        sys.exit(f"{page}: its generated blocks differ from what the run files give (run scripts/results-vpam-page.sh)")
    print(f"{page}: the generated blocks reproduce")
else:
    open(page + ".tmp", "w").write(new)
    os.replace(page + ".tmp", page)
EOF
if [ "${1:-}" != "--check" ]; then
  rm -rf docs/figures/leaderboard
  mkdir -p out
  ./osil-bench leaderboard results/vpam results/plans --format html --figures docs/figures/leaderboard \
    >out/leaderboard.html
  echo "results-vpam-page: $page, docs/figures/leaderboard/, out/leaderboard.html" >&2
fi
