# shellcheck shell=bash
# Shared by scripts/demo and scripts/test: Debian packages, the one-line sudo hint, cmake helpers.
# SPDX-License-Identifier: Apache-2.0

HYMPO_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export HYMPO_ROOT
JOBS="${JOBS:-$(nproc 2>/dev/null || echo 2)}"

# Everything the library, tests, examples and benchmarks use, all from Debian 12.
HYMPO_PACKAGES=(g++ clang cmake make pkg-config libeigen3-dev catch2 libbenchmark-dev
                libcli11-dev nlohmann-json3-dev libbox2d-dev libode-dev gnuplot-nox libclang-rt-14-dev
                clang-format-14 ccache ninja-build libsodium-dev pybind11-dev python3-dev python3-numpy)

# Distributed training (include/hympo/dist, hympo_mpi_train): only scripts/test installs MPI;
# without it everything else builds and tests.
HYMPO_MPI_PACKAGES=(libopenmpi-dev openmpi-bin)
# The viewer's tests (viewer/test: the format parser under node, the page in headless chromium):
# only scripts/test installs them (and npm, when the machine's node has none).
HYMPO_VIEWER_PACKAGES=(nodejs chromium)
# The optional OpenBLAS backend of nn::gemm (-DHYMPO_BLAS=openblas; cmake/hympo_blas.cmake): only
# scripts/test installs it, for its blas suite.
HYMPO_BLAS_PACKAGES=(libopenblas-pthread-dev)
# The Python module's packaging test (pip install into a venv): only scripts/test installs them.
HYMPO_PIP_PACKAGES=(python3-venv python3-setuptools python3-wheel python3-pip)

log() { printf '\n==> %s\n' "$*" >&2; }

# Installs what is missing (HYMPO_PACKAGES and any packages given as arguments) when root;
# otherwise prints the one command to run and stops.
ensure_packages() {
  local missing=()
  local p
  for p in "${HYMPO_PACKAGES[@]}" "$@"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
      missing+=("$p")
    fi
  done
  if [ "${#missing[@]}" -eq 0 ]; then
    return 0
  fi
  if [ "$(id -u)" -eq 0 ]; then
    log "installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  else
    echo "hympo needs these Debian packages; install them, then run this script again:" >&2
    echo "  sudo apt-get install -y ${missing[*]}" >&2
    exit 1
  fi
}

# configure_build DIR [cmake args...]: configure (once) and build DIR (only the targets in
# $HYMPO_TARGETS when it is set, e.g. HYMPO_TARGETS=hympo_pendulum).
configure_build() {
  local dir="$1"
  shift
  local extra=()
  if command -v ccache >/dev/null 2>&1; then
    extra+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  fi
  # Ninja schedules object files across targets (make waits for a whole library before the
  # program that links it starts compiling). A directory configured with another generator
  # earlier is configured afresh.
  local generator="Unix Makefiles"
  if command -v ninja >/dev/null 2>&1; then
    generator="Ninja"
  fi
  if [ -f "$dir/CMakeCache.txt" ] && ! grep -qx "CMAKE_GENERATOR:INTERNAL=$generator" "$dir/CMakeCache.txt"; then
    rm -rf "$dir/CMakeCache.txt" "$dir/CMakeFiles"
  fi
  extra+=(-G "$generator")
  cmake -S "$HYMPO_ROOT" -B "$dir" "${extra[@]}" "$@" >"$dir.configure.log" 2>&1 || {
    cat "$dir.configure.log" >&2
    echo "cmake configure failed for $dir (log above)" >&2
    exit 1
  }
  # shellcheck disable=SC2086  # HYMPO_TARGETS is a space-separated list
  cmake --build "$dir" -j "$JOBS" ${HYMPO_TARGETS:+--target $HYMPO_TARGETS}
}
