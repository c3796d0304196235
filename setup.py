# SPDX-License-Identifier: Apache-2.0
"""pip install for the Python module `hympo` (python/hympo_module.cpp, the default registry of
action spaces). Offline, from Debian's packages alone (pybind11-dev, python3-dev,
libeigen3-dev, python3-setuptools):

    python3 -m venv --system-site-packages venv      # numpy from python3-numpy
    venv/bin/pip install --no-build-isolation .

One translation unit: about 90 CPU-s and 2 GB of memory to compile (docs/python.md).
Environment knobs: HYMPO_PYTHON_SPACES="1,2;0,3" builds those action spaces instead of the
default set (as CMake's option of that name), HYMPO_OPT="-O1" the optimisation level, and
HYMPO_NATIVE=0 a portable build (CI's packaging test uses all three to keep it short), and
HYMPO_DEBUG_INFO=1 keeps Python's -g (left out by default).
hympo.envs gets the lander when pkg-config finds Box2D (libbox2d-dev) and peg-in-hole when it
finds ODE (libode-dev); HYMPO_PYTHON_ENVS=0 leaves both out."""
import os
import shutil
import subprocess
import sysconfig

from setuptools import Extension, setup

here = os.path.dirname(os.path.abspath(__file__))
includes = [os.path.join(here, "include"), "/usr/include/eigen3"]
try:  # pybind11's own package when installed (pip's or python3-pybind11), else pybind11-dev's headers
    import pybind11

    includes.append(pybind11.get_include())
except ImportError:
    pass

flags = ["-std=c++20", os.environ.get("HYMPO_OPT", "-O2"), "-DNDEBUG", "-fvisibility=hidden", "-ffp-contract=off"]
# Python's own CFLAGS carry -g: debug information for Eigen's templates makes the module many
# times larger and its build slower. HYMPO_DEBUG_INFO=1 keeps it.
if os.environ.get("HYMPO_DEBUG_INFO", "0") != "1":
    flags.append("-g0")
macros = []
spaces = os.environ.get("HYMPO_PYTHON_SPACES", "").strip()
if spaces:  # "1,2;0,3" -> Space<1, 2>, Space<0, 3>
    macros.append(("HYMPO_PYTHON_SPACES", ", ".join("Space<%s>" % s.strip() for s in spaces.split(";") if s.strip())))
if sysconfig.get_platform().startswith("linux-x86_64") and os.environ.get("HYMPO_NATIVE", "1") == "1":
    flags.append("-march=native")  # as hympo's C++ programs; HYMPO_NATIVE=0 for a portable build
    compiler = os.environ.get("CXX") or os.environ.get("CC") or sysconfig.get_config_var("CXX") or ""
    if "clang" not in compiler:
        # GCC inserts vzeroupper only with -fexpensive-optimizations (on from -O2): at HYMPO_OPT=-O1
        # the dirty AVX state slowed the SSE-only libode 2.5x (docs/benchmarks.md, "Build times").
        flags.append("-fexpensive-optimizations")

sources = [os.path.join("python", "hympo_module.cpp")]
libraries, library_dirs = [], []


def pkg_config(package):
    """The compile and link flags of a pkg-config package, or None when it is not installed."""
    if not shutil.which("pkg-config") or subprocess.run(["pkg-config", "--exists", package]).returncode != 0:
        return None
    out = subprocess.run(["pkg-config", "--cflags", "--libs", package], check=True, capture_output=True, text=True)
    return out.stdout.split()


if os.environ.get("HYMPO_PYTHON_ENVS", "1") != "0":
    for package, macro, extra in (("box2d", "HYMPO_PYTHON_BOX2D", []),
                                  ("ode", "HYMPO_PYTHON_ODE", [os.path.join("examples", "ode", "arm_hand.cpp")])):
        found = pkg_config(package)
        if found is None:
            continue
        macros.append((macro, None))
        sources += extra
        for f in found:
            if f.startswith("-I"):
                includes.append(f[2:])
            elif f.startswith("-L"):
                library_dirs.append(f[2:])
            elif f.startswith("-l"):
                libraries.append(f[2:])
            elif f.startswith("-D"):
                name, _, value = f[2:].partition("=")
                macros.append((name, value or None))

setup(
    name="hympo",
    version="0.1.0",
    description="Hybrid MPO (continuous and discrete actions) from Python",
    license="Apache-2.0",
    ext_modules=[Extension("hympo", sources, include_dirs=includes, define_macros=macros, libraries=libraries,
                           library_dirs=library_dirs, extra_compile_args=flags, language="c++")],
    python_requires=">=3.9",
    install_requires=["numpy"],
    zip_safe=False,
)
