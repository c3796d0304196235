#!/usr/bin/env bash
# Runs torch_mpo.py as a fair peer (notes/benchmarking.md): the system Python with Debian's
# torch, OpenBLAS (not the reference BLAS) with its AVX-512 kernel, and jemalloc preloaded.
# Needs: apt-get install python3-torch libopenblas0-openmp libjemalloc2
# SPDX-License-Identifier: Apache-2.0
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
ob=/usr/lib/x86_64-linux-gnu/openblas-openmp
[ -e "$ob/libblas.so.3" ] || { echo "run_peer.sh: needs libopenblas0-openmp" >&2; exit 1; }
export LD_LIBRARY_PATH="$ob${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export LD_PRELOAD=/usr/lib/x86_64-linux-gnu/libjemalloc.so.2
# jemalloc keeps the pages it frees (no decay): with its default decay every 31 MB activation
# that torch allocates anew is faulted in again, which made each elementwise op over the
# critic's 30720 x 256 batch about 70 ms instead of 1-4 and even slowed torch's matmul to 46
# GFLOP/s (196 with this setting; docs/benchmarks.md, issue 39). glibc's malloc with raised
# mmap and trim thresholds is as fast; the default glibc settings are 2.8x slower at small.
export MALLOC_CONF="dirty_decay_ms:-1,muzzy_decay_ms:-1"
# The peer's thread count follows its --threads flag (torch.set_num_threads and OpenBLAS's
# OpenMP pool alike); 1 without it.
threads=1
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
  case "${args[$i]}" in
    --threads) threads="${args[$((i + 1))]:-1}" ;;
    --threads=*) threads="${args[$i]#--threads=}" ;;
  esac
done
export OMP_NUM_THREADS="$threads"
unset OPENBLAS_CORETYPE OPENBLAS_L2_SIZE
exec /usr/bin/python3 "$here/torch_mpo.py" "$@"
