#!/usr/bin/env bash
# Runs osil-bench over Open MPI ranks: rank r runs shard r/size (no communication between ranks; cells are claimed,
# so ranks never run one cell twice). Either a plan or run arguments:
#   scripts/mpi-run.sh 8 --plan results/plans/vpam-leaderboard.plan.json
#   scripts/mpi-run.sh 8 --suite vpam --learner ddt --budget standard --seeds 3 --out runs/
# then writes the leaderboard once every rank is done. Extra mpirun options (hosts, a hostfile) in MPIRUN_ARGS;
# OSIL_BIN names another osil-bench binary (default: build/osil-bench, built by ./osil-bench on first use).
set -euo pipefail
ranks="${1:?usage: mpi-run.sh N_RANKS run-arguments...}"
shift
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${OSIL_BIN:-$root/build/osil-bench}"
[ -n "${OSIL_BIN:-}" ] || "$root/osil-bench" list >/dev/null # builds once
as_root=()
[ "$(id -u)" -ne 0 ] || as_root=(--allow-run-as-root) # containers run as root; Open MPI refuses it unasked
# shellcheck disable=SC2086 # MPIRUN_ARGS is a list of options
mpirun "${as_root[@]}" -np "$ranks" ${MPIRUN_ARGS:-} -x OMP_NUM_THREADS=1 -x OPENBLAS_NUM_THREADS=1 \
  "$root/scripts/pinned-kernels.sh" "$bin" run --shard auto --no-progress --quiet "$@"
plan=$(printf '%s\n' "$@" | awk 'prev=="--plan"{print; exit} {prev=$0}')
if [ -n "$plan" ]; then
  # Every cell is done: this pass only writes the plan's leaderboard.json (and runs what a failed rank left).
  "$root/scripts/pinned-kernels.sh" "$bin" run --plan "$plan" --no-progress --quiet
else
  "$bin" leaderboard "$(printf '%s\n' "$@" | awk 'prev=="--out"{print; exit} {prev=$0}')"
fi
