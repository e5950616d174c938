#!/usr/bin/env bash
# Commits each finished cell of a plan at once (its run file, learning curve and trained model), one commit per cell,
# so a machine that is lost loses at most the cells still training. Only the cell's own files enter the
# commit, whatever else is staged. Usage: scripts/commit-finished-cells.sh PLAN [--watch SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
plan=$1
interval=0
[ "${2:-}" = "--watch" ] && interval=${3:?--watch needs seconds}
commit_finished() {
  python3 - "$plan" <<'EOF' | while IFS=$'\t' read -r path label; do
import json, sys
plan = json.load(open(sys.argv[1]))
for c in plan["cells"]:
    label = c["learner"] + ("+" + c["variant"] if c.get("variant") else "") + \
        ("" if c.get("budget", "quick") == "quick" else "@" + c["budget"])
    print(f"{c['path']}\t{label} {c['setting']} seed {c['seed']}")
EOF
    [ -f "$path" ] || continue
    [ -n "$(git status --porcelain -- "$path")" ] || continue  # committed already
    python3 -c "import json,sys; sys.exit(json.load(open(sys.argv[1])).get('status') != 'ok')" "$path" || continue
    stem=${path%.json}
    files=("$path")
    [ -f "$stem.curve.jsonl" ] && files+=("$stem.curve.jsonl")
    # Models go in where .gitignore lets them (screening runs keep their run files and curves only).
    [ -d "$stem.model" ] && ! git check-ignore -q "$stem.model" && files+=("$stem.model")
    for attempt in 1 2 3; do  # another git command may hold the index for a moment
      if git add -- "${files[@]}" && git commit -q -m "results: $label" -- "${files[@]}"; then
        echo "committed $label" >&2
        break
      fi
      sleep 5
    done
  done
}
commit_finished
while [ "$interval" -gt 0 ]; do
  sleep "$interval"
  commit_finished
done
