#!/usr/bin/env bash
# Runs osil-bench as a Slurm job array: one array task per shard, one CPU and one torch thread each; cells are
# claimed, so tasks never run one cell twice, and a requeued task resumes its cell from the training checkpoint.
# Either a plan or run arguments:
#   scripts/slurm-array.sh 24 --plan results/plans/vpam-leaderboard.plan.json
#   scripts/slurm-array.sh 24 --suite vpam --learner ddt --budget standard --seeds 3 --out runs/
# With a plan, a last job (after the array, whatever its tasks' exit codes) writes the plan's leaderboard.json.
# Prints the array's job id. Extra sbatch options (partition, account, time) in SBATCH_ARGS; OSIL_BIN names another
# osil-bench binary (default: build/osil-bench, built by ./osil-bench on first use). The output folder must be on a
# file system every node sees.
set -euo pipefail
shards="${1:?usage: slurm-array.sh N_SHARDS run-arguments...}"
shift
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${OSIL_BIN:-$root/build/osil-bench}"
[ -n "${OSIL_BIN:-}" ] || "$root/osil-bench" list >/dev/null # build once on the submit host
args=$(printf ' %q' "$@")
# shellcheck disable=SC2086 # SBATCH_ARGS is a list of options
array=$(sbatch --parsable --array="0-$((shards - 1))" --cpus-per-task=1 --requeue --job-name=osil-bench \
  ${SBATCH_ARGS:-} --export=ALL,OMP_NUM_THREADS=1,OPENBLAS_NUM_THREADS=1 \
  --wrap="$root/scripts/pinned-kernels.sh $bin run --shard auto --no-progress --quiet$args")
plan=$(printf '%s\n' "$@" | awk 'prev=="--plan"{print; exit} {prev=$0}')
if [ -n "$plan" ]; then
  # shellcheck disable=SC2086
  sbatch --parsable --dependency="afterany:$array" --cpus-per-task=1 --job-name=osil-bench-leaderboard \
    ${SBATCH_ARGS:-} --export=ALL,OMP_NUM_THREADS=1,OPENBLAS_NUM_THREADS=1 \
    --wrap="$root/scripts/pinned-kernels.sh $bin run --plan $(printf '%q' "$plan") --no-progress --quiet" >/dev/null
fi
echo "$array"
