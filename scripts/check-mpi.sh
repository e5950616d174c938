#!/usr/bin/env bash
# The MPI adapter, run for real (docs/scale-out.md): a small plan (scripts/small-plan.sh: 16 smoke cells) run
# once by one local process and once by scripts/mpi-run.sh over 2 Open MPI ranks on this machine. Every run file, learning curve and the leaderboard must be equal, field for field, except
# wall-clock. Usage: [OSIL_BIN=path] scripts/check-mpi.sh [WORK_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-$(mktemp -d)}
export OSIL_BIN=$(realpath "${OSIL_BIN:-build/osil-bench}")
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
mkdir -p "$work"


echo "check-mpi: the plan by one process in $work/a" >&2
plan_a=$(scripts/small-plan.sh "$work/a" "MPI check")
t0=$(date +%s)
"$OSIL_BIN" run --plan "$plan_a" --no-progress --quiet >"$work/a.log" 2>&1
t1=$(date +%s)
echo "check-mpi: the plan over 2 MPI ranks in $work/b" >&2
plan_b=$(scripts/small-plan.sh "$work/b" "MPI check")
scripts/mpi-run.sh 2 --plan "$plan_b" >"$work/b.log" 2>&1
t2=$(date +%s)
echo "check-mpi: one process $((t1 - t0)) s, 2 ranks $((t2 - t1)) s; comparing" >&2
python3 scripts/compare_campaigns.py check-mpi "$work/a" "$work/b"
