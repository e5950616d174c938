#!/usr/bin/env bash
# Regenerates what docs/results-vpam.md shows from the committed run files: the leaderboard table (between the
# leaderboard markers, exactly as `osil-bench leaderboard results/vpam results/plans --format md` prints it), the
# figures under docs/figures/leaderboard/, and the HTML page (out/leaderboard.html, not committed: it is the same
# tables with the figures inline). With --check, changes nothing and exits 1 if the page's table is not what the
# run files give.
set -euo pipefail
cd "$(dirname "$0")/.."
page=docs/results-vpam.md
begin='<!-- leaderboard:begin (scripts/results-vpam-page.sh) -->'
end='<!-- leaderboard:end -->'
table=$(mktemp)
trap 'rm -f "$table" "$table.page"' EXIT
./osil-bench leaderboard results/vpam results/plans --format md >"$table"
python3 - "$page" "$table" "$begin" "$end" "${1:-}" <<'EOF'
import sys
page, table, begin, end, mode = sys.argv[1:6]
text = open(page).read()
if begin not in text or end not in text:
    sys.exit(f"{page}: no '{begin}' ... '{end}' block")
head, rest = text.split(begin, 1)
_, tail = rest.split(end, 1)
new = head + begin + "\n\n" + open(table).read().rstrip("\n") + "\n\n" + end + tail
if mode == "--check":
    if new != text:
        sys.exit(f"{page}: the leaderboard block differs from what the run files give (run scripts/results-vpam-page.sh)")
    print(f"{page}: the leaderboard block reproduces")
else:
    open(page + ".tmp", "w").write(new)
    import os
    os.replace(page + ".tmp", page)
EOF
if [ "${1:-}" != "--check" ]; then
  rm -rf docs/figures/leaderboard
  mkdir -p out
  ./osil-bench leaderboard results/vpam results/plans --format html --figures docs/figures/leaderboard \
    >out/leaderboard.html
  echo "results-vpam-page: $page, docs/figures/leaderboard/, out/leaderboard.html" >&2
fi
