#!/usr/bin/env bash
# Runs learners on every setting of every suite at a tiny budget (smoke, 300 env steps, d 16): each trains, is
# scored and writes its run file, or the line says why not. Minutes per learner; not in the tests, which cover one
# setting of each suite family.
#   scripts/check-every-setting.sh [learner ...]     default: dcrl cbmrl trans4osil
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bench="$root/osil-bench"
out="$(mktemp -d)"
learners=("$@")
[ ${#learners[@]} -eq 0 ] && learners=(dcrl cbmrl trans4osil)
fail=0
for suite in $("$bench" list | awk '/^Suites:/{f=1;next} /^Learners:/{f=0} f && /^  [a-z]/{print $1}'); do
  for setting in $("$bench" list | awk -v s="$suite" '$1==s{f=1;next} /^  [a-z]/{f=0} f && /^      /{print $1}'); do
    for l in "${learners[@]}"; do
      if "$bench" run --suite "$suite" --setting "$setting" --learner "$l" --budget smoke --seeds 1 --quiet \
        --learner-option env_steps=300 --learner-option d_model=16 --learner-option ff=32 --out "$out" \
        >"$out/last.log" 2>&1; then
        echo "ok    $suite $setting $l"
      else
        echo "FAIL  $suite $setting $l: $(tail -1 "$out/last.log")"
        fail=1
      fi
    done
  done
done
rm -rf "$out"
exit $fail
