#!/usr/bin/env bash
# The ONE list of Debian packages osil-bench needs. Idempotent: installs only what is missing.
# Usage: scripts/install-deps.sh [--check]   (--check: exit 1 if something is missing, install nothing)
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libbox2d-dev            # maze physics and ray casts (2.4.1)
  libfcl-dev libccd-dev   # obstacle placement checks (0.7.0; always GST_INDEP)
  libeigen3-dev           # geometry (FCL's types)
  nlohmann-json3-dev      # JSON and CBOR
  libcli11-dev            # command line
  libcairo2-dev           # SVG / PNG figures
  libgtest-dev libgmock-dev libbenchmark-dev
  libtorch-dev libopenblas0-pthread   # networks, autograd (1.13.1); OpenBLAS or it is 3.5x slower
  libmujoco-dev libqhull-dev          # MuJoCo 2.2.2; its CMake config needs libqhull_r headers
  chromium                            # the HTML leaderboard's check in a headless browser
  libegl-dev libegl-mesa0 libgl1-mesa-dri  # MuJoCo's offscreen view: EGL on Mesa's software rasteriser
  ffmpeg                              # rollout videos
  json-schema-test-suite              # the official cases the schema validator is tested against
  clang libclang-rt-14-dev            # the libFuzzer targets (cmake -DOSIL_FUZZ=ON, docs/reliability.md)
  pybind11-dev python3-dev python3-numpy  # import osil_bench (docs/python.md)
  openmpi-bin libopenmpi-dev          # scripts/mpi-run.sh and its check (docs/scale-out.md)
  slurm-wlm munge                     # scripts/check-slurm.sh: a single-node Slurm (docs/scale-out.md)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
if [ "${1:-}" = "--check" ]; then
  echo "missing Debian packages: ${missing[*]}" >&2
  exit 1
fi

echo "osil-bench: installing Debian packages: ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
