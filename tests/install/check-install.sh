#!/usr/bin/env bash
# The installed package, used from outside the tree: installs BUILD_DIR into a fresh prefix, builds a learner plugin
# in a clean folder with find_package(osil_bench), and runs it through the installed osil-bench (which reads the
# installed MuJoCo models and schema, not the source tree's). Usage: tests/install/check-install.sh BUILD_DIR
set -euo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
build=$(realpath "$1")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >"$work/install.log"
cmake -S "$src/tests/install/plugin" -B "$work/plugin" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DLEARNER_SOURCE="$src/tests/benchmark/plugin/tiny_learner.cc" >"$work/configure.log"
cmake --build "$work/plugin" >"$work/build.log"
cd "$work"  # not the source tree: nothing may be found through the working directory
bin="$work/prefix/bin/osil-bench"
"$bin" --plugin "$work/plugin/liboutside_learner.so" run --suite vpam --learner tiny-straight \
  --setting single-map/no-obstacles/coords --seeds 1 --budget smoke --out "$work/out" >"$work/run.log" 2>&1
test -f "$work/out/vpam/single-map/no-obstacles/coords/tiny-straight@smoke/seed_0.json"
# The installed binary's MuJoCo suites and verify read the installed copies.
"$bin" list | grep -qx "MuJoCo models: $work/prefix/share/osil_bench/mujoco-assets" ||
  { echo "check-install: the installed osil-bench does not read its installed models" >&2; exit 1; }
OSIL_MUJOCO_ASSETS= "$bin" run --suite gymnasium --setting reacher/no-disturbance --learner match --seeds 1 \
  --budget smoke --out "$work/out" >>"$work/run.log" 2>&1
"$bin" verify "$work/out" --no-datasets >>"$work/run.log" 2>&1
# The installed Python module, imported from the prefix by the interpreter it was built for, reads the installed
# models too (skipped in builds without the module).
module=$(find "$work/prefix/lib" -path '*-packages/osil_bench*.so' 2>/dev/null | head -n 1)
if [ -n "$module" ]; then
  python=$(cat "$build/python/interpreter")
  got=$(PYTHONPATH=$(dirname "$module") "$python" -c \
    'import osil_bench; d = osil_bench.Dataset.generate("gymnasium", "reacher/no-disturbance", seed=0, scale="smoke"); print(osil_bench.mujoco_assets())')
  [ "$got" = "$work/prefix/share/osil_bench/mujoco-assets" ] ||
    { echo "check-install: the installed Python module reads its models from '$got'" >&2; exit 1; }
fi
echo "check-install: the installed package built an outside plugin that ran and verified ($work/prefix)"
