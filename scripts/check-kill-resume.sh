#!/usr/bin/env bash
# Kill -9 during a campaign (docs/reliability.md): runs a small plan (several learners and settings at the smoke
# budget, DDT's training with checkpoints among them) once uninterrupted, then again killing every process of it
# with SIGKILL at KILLS random moments, restarting after each, until the plan has no missing cell. The two
# campaigns' run files, learning curves and leaderboards must be equal, field for field, except what is wall-clock
# (timing, the leaderboard's generation time). The cell ids and provenance name the commit the binary was built
# from, so the checkout may move while the check runs; do not rebuild the binary meanwhile.
# Usage: [OSIL_BIN=path] scripts/check-kill-resume.sh [KILLS] [WORK_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
kills=${1:-20}
work=${2:-$(mktemp -d)}
bin=${OSIL_BIN:-build/osil-bench}
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
mkdir -p "$work"

make_plan() {  # $1: output folder of the campaign
  local plan="$1/plan.json"
  rm -f "$plan"
  "$bin" plan --suite vpam --setting single-map/obstacles/coords single-map/no-obstacles/coords --learner ddt \
    --seeds 2 --budget smoke --out "$1" --write "$plan" --description "kill -9 check" >/dev/null 2>&1
  for learner in match replay dcrl; do
    "$bin" plan --suite vpam --setting single-map/obstacles/coords --learner "$learner" --seeds 2 --budget smoke \
      --out "$1" --write "$plan" >/dev/null 2>&1
  done
  "$bin" plan --suite metaworld --setting shelf-place/disturbance --learner match --seeds 2 --budget smoke \
    --out "$1" --write "$plan" >/dev/null 2>&1
  echo "$plan"
}

missing() { "$bin" run --plan "$1" --dry-run 2>&1 | grep -cE ' seed [0-9]+: ' || true; }

echo "check-kill-resume: uninterrupted campaign in $work/a" >&2
plan_a=$(make_plan "$work/a")
"$bin" run --plan "$plan_a" --jobs 2 >"$work/a.log" 2>&1

echo "check-kill-resume: the same campaign in $work/b, killed $kills times" >&2
plan_b=$(make_plan "$work/b")
done_kills=0
seed=1
while [ "$(missing "$plan_b")" -gt 0 ]; do
  setsid "$bin" run --plan "$plan_b" --jobs 2 >>"$work/b.log" 2>&1 &
  leader=$!
  if [ "$done_kills" -lt "$kills" ]; then
    # A moment in 0.5-12 s: within one smoke cell's training, its evaluation or its file writes.
    sleep "$(python3 -c "import random; random.seed($seed); print(round(random.uniform(0.5, 12), 2))")"
    seed=$((seed + 1))
    if kill -0 "$leader" 2>/dev/null; then
      kill -9 -- "-$leader" 2>/dev/null || true
      done_kills=$((done_kills + 1))
      echo "check-kill-resume: kill $done_kills, $(missing "$plan_b") cells still missing" >&2
    fi
  fi
  wait "$leader" 2>/dev/null || true
done
echo "check-kill-resume: $done_kills kills; comparing" >&2

python3 scripts/compare_campaigns.py check-kill-resume "$work/a" "$work/b"
