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
