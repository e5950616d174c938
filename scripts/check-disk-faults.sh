#!/usr/bin/env bash
# A full disk and a read-only output folder, on real file systems (docs/reliability.md): mounts a small tmpfs as
# `--out` (root, as in the project's containers). Each step expects a clear error and a non-zero exit code, every
# good file left as it was, no temporary left behind, and the next run with room to complete:
#   1. a 24 kB disk: the second of two run files does not fit;
#   2. a 1 MB disk: DDT's training checkpoint (about 1.5 MB at the smoke budget) does not fit;
#   3. the same disk remounted read-only.
# Usage: [OSIL_BIN=path] scripts/check-disk-faults.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bin=$(realpath "${OSIL_BIN:-build/osil-bench}")
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
mnt=$(mktemp -d)
trap 'umount "$mnt" 2>/dev/null || true; rmdir "$mnt"' EXIT
fail() { echo "check-disk-faults: FAILED: $*" >&2; exit 1; }
snapshot() { (cd "$mnt" && find . -name 'seed_*.json' -type f -print0 | sort -z | xargs -0r md5sum); }
leftovers() { find "$mnt" \( -name '*.tmp*' -o -name '*.claim' \) | head -5; }
# expect_error CODE LOG CMD...: the command fails with exit code CODE and a "cannot write" message (2: the run
# stops; 1: a cell failed, its run file records the error, and the run went on).
expect_error() {
  local code=$1 log=$2 rc=0
  shift 2
  "$@" >"$log" 2>&1 || rc=$?
  [ "$rc" -eq "$code" ] || fail "expected exit code $code, got $rc: $*; $(tail -n 3 "$log")"
  grep -q "cannot write" "$log" || fail "no 'cannot write' message: $(tail -n 3 "$log")"
  echo "check-disk-faults:   error as expected: $(grep -m1 'cannot write' "$log")" >&2
}
vpam() { "$bin" run --suite vpam --setting single-map/no-obstacles/coords --budget smoke --out "$mnt/r" "$@"; }

echo "check-disk-faults: 1. a 24 kB tmpfs, two match run files" >&2
mount -t tmpfs -o size=24k tmpfs "$mnt"
vpam --learner match --seeds 1 >/dev/null 2>&1 || fail "the first run file did not fit"
before=$(snapshot)
expect_error 2 "$mnt.log" vpam --learner match --seeds 2
[ "$(snapshot | head -n 1)" = "$before" ] || fail "the good run file changed"
[ -z "$(leftovers)" ] || fail "left behind: $(leftovers)"
mount -o remount,size=1m "$mnt"
vpam --learner match --seeds 2 >/dev/null 2>&1 || fail "the run with room did not complete"

echo "check-disk-faults: 2. a 1 MB tmpfs, DDT's checkpoint" >&2
before=$(snapshot)
expect_error 1 "$mnt.log" vpam --learner ddt --seeds 1
grep -q '"status": "failed"' "$mnt/r/vpam/single-map/no-obstacles/coords/ddt@smoke/seed_0.json" ||
  fail "the failed cell's run file does not record the failure"
[ "$(snapshot | grep -v ddt@smoke)" = "$before" ] || fail "a good run file changed"
[ -z "$(leftovers)" ] || fail "left behind: $(leftovers)"
mount -o remount,size=64m "$mnt"
vpam --learner ddt --seeds 1 >/dev/null 2>&1 || fail "the DDT run with room did not complete"

echo "check-disk-faults: 3. the folder read-only" >&2
mount -o remount,ro "$mnt"
before=$(snapshot)
expect_error 2 "$mnt.log" vpam --learner match --seeds 3
[ "$(snapshot)" = "$before" ] || fail "a good run file changed"
rm -f "$mnt.log"
echo "check-disk-faults: passed" >&2
