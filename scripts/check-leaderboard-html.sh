#!/usr/bin/env bash
# Opens a leaderboard page (`osil-bench leaderboard ... --format html`) in Debian's headless Chromium and checks what a
# reader would see: the page loads from disk, every image decodes, every learner and setting named on the command line
# is in the rendered page, and the browser logs no console error.
# Usage: scripts/check-leaderboard-html.sh PAGE.html [NAME ...]    (exit 0: all checks passed)
set -euo pipefail
page=$1
shift
chromium=${CHROMIUM:-/usr/bin/chromium}
[ -x "$chromium" ] || { echo "check-leaderboard-html: no $chromium (scripts/install-deps.sh installs chromium)" >&2; exit 2; }
[ -f "$page" ] || { echo "check-leaderboard-html: no page '$page'" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
url="file://$(realpath "$page")"
# The flags keep Chromium off the network (this machine has none) and out of the user's profile.
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
  --disable-component-update --disable-sync --user-data-dir="$work/profile" --enable-logging=stderr --v=0)
# The page's load script marks <body data-figures-decoded="k/n">: k of its n data-URI figures decoded. On a loaded
# machine (the tests beside trainings, or under a sanitizer) an image may not have decoded when the first budget is
# spent; a page whose figures do not decode fails every try.
decoded_all() {
  local d
  d=$(grep -o 'data-figures-decoded="[0-9]*/[0-9]*"' "$work/dom.html" | grep -o '[0-9]*/[0-9]*' || true)
  [ -n "$d" ] && [ "${d%/*}" = "${d#*/}" ]
}
for budget in 5000 30000 120000; do
  "$chromium" "${flags[@]}" --virtual-time-budget=$budget --dump-dom "$url" >"$work/dom.html" 2>"$work/log.txt" || {
    echo "check-leaderboard-html: chromium failed on $url" >&2
    tail -20 "$work/log.txt" >&2
    exit 1
  }
  if decoded_all; then break; fi
done
fail=0
grep -q "osil-bench leaderboard" "$work/dom.html" || { echo "page did not render (no title in the DOM)" >&2; fail=1; }
for name in "$@"; do
  grep -qF -- "$name" "$work/dom.html" || { echo "not on the page: $name" >&2; fail=1; }
done
# Console messages reach stderr as CONSOLE(...) lines; any error, or an uncaught exception, fails the check.
if grep -E 'CONSOLE.*(Uncaught|Error|error)|Failed to load resource' "$work/log.txt" >&2; then
  echo "console errors above" >&2
  fail=1
fi
decoded=$(grep -o 'data-figures-decoded="[0-9]*/[0-9]*"' "$work/dom.html" | grep -o '[0-9]*/[0-9]*' || true)
if [ -z "$decoded" ] || [ "${decoded%/*}" != "${decoded#*/}" ]; then
  echo "figures decoded: ${decoded:-none, the load script did not run}" >&2
  fail=1
fi
# The images: a screenshot is taken only when the page laid out; its size says the figures took space.
"$chromium" "${flags[@]}" --window-size=1280,4000 --screenshot="$work/shot.png" "$url" 2>>"$work/log.txt" >/dev/null || true
if [ ! -s "$work/shot.png" ]; then
  echo "no screenshot: the page did not lay out" >&2
  fail=1
fi
[ "$fail" -eq 0 ] && echo "check-leaderboard-html: $page loads, figures decoded $decoded, $# names found, no console error"
exit $fail
