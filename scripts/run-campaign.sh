#!/usr/bin/env bash
# Runs the leaderboard campaigns' missing cells (results/plans/{vpam,mujoco,manipulation}-leaderboard.plan.json) in
# the campaign's order, one single-thread worker per core, and commits each finished cell at once. Any machine can
# continue where another stopped: workers claim cells, a cell whose worker was killed resumes from its training
# checkpoint, and a cell done by any commit is skipped.
#
# Order, breadth first: every row's seed 0 before any seed 1, so each learner has a number on every setting before
# any number gets its error bar; within seed 0 the baselines before DDT's kept-actor cells whose kept point is the
# final one (those repeat the `final` row's numbers wherever the training is the same).
#
# Usage: scripts/run-campaign.sh [--workers N] [--binary PATH] [--no-commit] [--dry-run]
#   --workers N    worker processes (default 2: the two cores)
#   --binary PATH  the osil-bench binary (default build/osil-bench; a copy keeps a rebuild from replacing it mid-run)
#   --no-commit    leave finished cells uncommitted
#   --dry-run      print each step's missing cells, run nothing (a '*' step counts those of the steps before it too)
set -euo pipefail
cd "$(dirname "$0")/.."
workers=2 bin=build/osil-bench commit=1 dry=0
while [ $# -gt 0 ]; do
  case $1 in
    --workers) workers=${2:?--workers needs a number}; shift 2 ;;
    --binary) bin=${2:?--binary needs a path}; shift 2 ;;
    --no-commit) commit=0; shift ;;
    --dry-run) dry=1; shift ;;
    *) echo "run-campaign.sh: unknown argument '$1' (see the usage at the top of the script)" >&2; exit 2 ;;
  esac
done
[[ $workers =~ ^[1-9][0-9]*$ ]] || { echo "run-campaign.sh: --workers must be a positive integer, not '$workers'" >&2; exit 2; }
[ -x "$bin" ] || { echo "run-campaign.sh: no osil-bench binary at '$bin' (build it, or pass --binary)" >&2; exit 2; }

# One step per line: plan, row ('*' = every row left), seed. A plan's '*' at seed 0 after its baselines' steps is
# DDT's kept-actor cells, so no DDT row is named twice here and in the plan scripts.
steps="
mujoco dcrl+critic-ddt 0
manipulation dcrl+critic-ddt 0
mujoco cbmrl 0
manipulation cbmrl 0
vpam * 0
mujoco * 0
manipulation * 0
vpam * 1
mujoco * 1
manipulation * 1
vpam * 2
mujoco * 2
manipulation * 2
"
for p in vpam mujoco manipulation; do
  [ -f "results/plans/$p-leaderboard.plan.json" ] || { echo "run-campaign.sh: results/plans/$p-leaderboard.plan.json is missing" >&2; exit 2; }
done

run_step() {  # plan row seed [extra flags]
  local plan=results/plans/$1-leaderboard.plan.json row=$2 seed=$3
  shift 3
  local filter=(--plan-seed "$seed")
  [ "$row" = "*" ] || filter+=(--plan-row "$row")
  "$bin" run --plan "$plan" "${filter[@]}" --jobs 1 "$@"
}

if [ "$dry" = 1 ]; then
  while read -r plan row seed; do
    [ -n "$plan" ] || continue
    n=$(run_step "$plan" "$row" "$seed" --dry-run 2>/dev/null | grep -c . || true)
    echo "$plan $row seed $seed: $n cell(s) to run"
  done <<<"$steps"
  exit 0
fi

source scripts/pinned-kernels.sh  # one thread per worker, the same kernels as every committed cell
mkdir -p out
committers=()
if [ "$commit" = 1 ]; then
  for p in vpam mujoco manipulation; do
    scripts/commit-finished-cells.sh "results/plans/$p-leaderboard.plan.json" --watch 60 >>"out/committer-$p.log" 2>&1 &
    committers+=($!)
  done
fi
trap 'kill "${committers[@]}" 2>/dev/null || true' EXIT

worker() {  # every worker walks the same steps; claims keep two from running one cell
  while read -r plan row seed; do
    [ -n "$plan" ] || continue
    run_step "$plan" "$row" "$seed" --worker || echo "run-campaign.sh: step '$plan $row seed $seed' had failures" >&2
  done <<<"$steps"
}
pids=()
for ((w = 0; w < workers; ++w)); do
  worker >"out/campaign-worker-$$-$w.log" 2>&1 &  # out/campaign-worker-<this pid>-<worker>.log
  pids+=($!)
  sleep 20  # the second worker claims after the first, not the same cell at the same instant
done
wait "${pids[@]}"
# Commit what the last minute finished, then the merged leaderboard over every suite.
[ "$commit" = 1 ] && for p in vpam mujoco manipulation; do scripts/commit-finished-cells.sh "results/plans/$p-leaderboard.plan.json"; done
"$bin" leaderboard results/vpam results/gymnasium results/metaworld results/manipulation results/plans --format json \
  >out/leaderboard.json.tmp && mv out/leaderboard.json.tmp results/leaderboard.json
