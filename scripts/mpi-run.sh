#!/usr/bin/env bash
# Run an osil-bench plan over Open MPI ranks: rank r runs shard r/size (no communication between ranks).
#   scripts/mpi-run.sh 8 --suite vpam --learner ddt --budget standard --seeds 3 --out runs/
set -euo pipefail
ranks="${1:?usage: mpi-run.sh N_RANKS run-arguments...}"
shift
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/osil-bench" list >/dev/null
mpirun -np "$ranks" -x OMP_NUM_THREADS=1 -x OPENBLAS_NUM_THREADS=1 \
  "$root/build/osil-bench" run --shard auto --no-progress --quiet "$@"
"$root/build/osil-bench" leaderboard "$(printf '%s\n' "$@" | awk 'prev=="--out"{print; exit} {prev=$0}')"
