# SPDX-License-Identifier: Apache-2.0
"""pip install for the Python module `hympo`. Offline, from Debian's packages alone (cmake,
pybind11-dev, python3-dev, libeigen3-dev, python3-setuptools):

    python3 -m venv --system-site-packages venv      # numpy from python3-numpy
    venv/bin/pip install --no-build-isolation .

The build is CMake's (the target hympo_python of python/CMakeLists.txt, with the flags written
once there): this file only passes the knobs below and places the module where pip wants it.
Each action space compiles in its own translation unit, on every core (CMAKE_BUILD_PARALLEL_LEVEL
or the machine's count). Environment knobs: HYMPO_PYTHON_SPACES="1,2;0,3" builds those action
spaces too (the default: none, the run-time-sized space serves every shape; as CMake's option of that name), HYMPO_OPT="-O1" the
optimisation level (default -O2), HYMPO_NATIVE=0 a portable build (CI's packaging test uses all
three to keep it short), HYMPO_DEBUG_INFO=1 debug information (-g), HYMPO_PYTHON_ENVS=0 leaves
the Box2D and ODE environments out of hympo.envs (otherwise they come with the engines CMake
finds: libbox2d-dev, libode-dev), HYMPO_BLAS=openblas the products on OpenBLAS (CMake's option of
that name; libopenblas-pthread-dev)."""
import os
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

here = os.path.dirname(os.path.abspath(__file__))


class CMakeBuild(build_ext):
    """Builds the module with CMake into the directory setuptools expects it in."""

    def build_extension(self, ext):
        out = os.path.abspath(os.path.dirname(self.get_ext_fullpath(ext.name)))
        build = os.path.abspath(os.path.join(self.build_temp, "cmake"))
        os.makedirs(build, exist_ok=True)
        opt = os.environ.get("HYMPO_OPT", "-O2")
        debug = " -g" if os.environ.get("HYMPO_DEBUG_INFO", "0") == "1" else ""
        flag = lambda name, default: "ON" if os.environ.get(name, default) == "1" else "OFF"
        args = [
            "-DCMAKE_BUILD_TYPE=Release",
            "-DCMAKE_CXX_FLAGS_RELEASE=%s -DNDEBUG%s" % (opt, debug),
            "-DCMAKE_LIBRARY_OUTPUT_DIRECTORY=" + out,
            "-DPython_EXECUTABLE=" + sys.executable,
            "-DHYMPO_BUILD_PYTHON=ON",
            "-DHYMPO_BUILD_TESTS=OFF",
            "-DHYMPO_BUILD_EXAMPLES=OFF",
            "-DHYMPO_BUILD_EXPERIMENTS=OFF",
            "-DHYMPO_BUILD_BENCHMARKS=OFF",
            "-DHYMPO_INSTALL=OFF",
            "-DHYMPO_WITH_MPI=OFF",
            "-DHYMPO_NATIVE=" + flag("HYMPO_NATIVE", "1"),
            "-DHYMPO_PYTHON_ENVS=" + flag("HYMPO_PYTHON_ENVS", "1"),
            "-DHYMPO_PYTHON_SPACES=" + os.environ.get("HYMPO_PYTHON_SPACES", "").strip(),
            "-DHYMPO_BLAS=" + os.environ.get("HYMPO_BLAS", "").strip(),
        ]
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 2))
        subprocess.run(["cmake", "-S", here, "-B", build] + args, check=True)
        subprocess.run(["cmake", "--build", build, "--target", "hympo_python", "-j", jobs], check=True)


setup(
    name="hympo",
    version="0.1.0",
    description="Hybrid MPO (continuous and discrete actions) from Python",
    license="Apache-2.0",
    ext_modules=[Extension("hympo", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    python_requires=">=3.9",
    install_requires=["numpy"],
    zip_safe=False,
)
