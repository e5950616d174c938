#!/usr/bin/env bash
# Writes the scale-out checks' plan (scripts/check-mpi.sh, scripts/check-slurm.sh): match, replay and DCRL on two
# VPAM settings and DDT on one, smoke budget, two seeds (16 cells), with OUT as its output folder; prints its path.
# Usage: OSIL_BIN=path scripts/small-plan.sh OUT DESCRIPTION
set -euo pipefail
out=$1 description=$2
plan="$out/plan.json"
rm -f "$plan"
for learner in match replay dcrl; do
  "$OSIL_BIN" plan --suite vpam --setting single-map/obstacles/coords single-map/no-obstacles/coords \
    --learner "$learner" --seeds 2 --budget smoke --out "$out" --write "$plan" --description "$description" >/dev/null 2>&1
done
"$OSIL_BIN" plan --suite vpam --setting single-map/obstacles/coords --learner ddt --seeds 2 --budget smoke \
  --out "$out" --write "$plan" >/dev/null 2>&1
echo "$plan"
