#!/usr/bin/env bash
# Run an osil-bench plan as a Slurm job array: one array task per shard, one CPU and one torch thread each.
#   scripts/slurm-array.sh 24 --suite vpam --learner ddt --budget standard --seeds 3 --out runs/
# then, when the array is done (or any time: missing cells are listed):
#   ./osil-bench leaderboard runs/
set -euo pipefail
shards="${1:?usage: slurm-array.sh N_SHARDS run-arguments...}"
shift
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/osil-bench" list >/dev/null   # build once on the submit host
sbatch --array="0-$((shards - 1))" --cpus-per-task=1 --job-name=osil-bench \
  --export=ALL,OMP_NUM_THREADS=1,OPENBLAS_NUM_THREADS=1 \
  --wrap="$root/build/osil-bench run --shard auto --no-progress --quiet $*"
