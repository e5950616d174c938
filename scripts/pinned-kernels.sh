#!/usr/bin/env bash
# One thread and the same kernels on every x86-64 CPU, for the process it starts (or, sourced, for this shell).
# One torch/OpenMP thread per process: two threads in one process measured several times slower on 2 vCPUs.
# Same seed, same numbers on every x86-64 CPU: OpenBLAS picks its kernels by CPU, and an AVX-512 Xeon sums in another
# order than an AMD EPYC (the golden-hash test failed on one). Pin the AVX2 kernels where the CPU has them; measured
# no slower there (docs/performance.md). LibTorch's own kernels likewise. Checked on the CPU it runs on, so a
# cluster's scheduler can start it on any node:  scripts/pinned-kernels.sh build/osil-bench run ...
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"
export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"
if grep -qw avx2 /proc/cpuinfo 2>/dev/null && grep -qw fma /proc/cpuinfo 2>/dev/null; then
  export OPENBLAS_CORETYPE="${OPENBLAS_CORETYPE:-Haswell}"
  export ATEN_CPU_CAPABILITY="${ATEN_CPU_CAPABILITY:-avx2}"
fi
if [ "${BASH_SOURCE[0]}" = "$0" ] && [ $# -gt 0 ]; then exec "$@"; fi
