// SPDX-License-Identifier: Apache-2.0
// The default `hympo` Python module: the action spaces below (hympo_python.hpp binds them).
// Each space costs about 2-3 s of compile time; a project adds its own with CMake's
// hympo_add_python_module(NAME ... SPACES ...), see docs/python.md.
#include "hympo_python.hpp"

#include "../examples/pendulum/pendulum.hpp"

#ifndef HYMPO_PYTHON_SPACES
// continuous 1-4 alone; 1-2 continuous with one 2- or 3-way choice (gears, grippers, modes);
// one 2-, 3- or 5-way choice alone; 2 continuous with two 2-way choices.
#define HYMPO_PYTHON_SPACES                                                                                \
  Space<1>, Space<2>, Space<3>, Space<4>, Space<1, 2>, Space<1, 3>, Space<2, 2>, Space<2, 3>, Space<0, 2>, \
      Space<0, 3>, Space<0, 5>, Space<2, 2, 2>
#endif
#ifndef HYMPO_PYTHON_MODULE
#define HYMPO_PYTHON_MODULE hympo
#endif

PYBIND11_MODULE(HYMPO_PYTHON_MODULE, m) {
  using namespace hympo_python;
  define_module<HYMPO_PYTHON_SPACES>(m);
  // hympo's C++ environments, for comparisons with other libraries and for runs that match the
  // C++ programs bit for bit (their spaces must be in the module to train on them).
  py::module_ envs = m.def_submodule("envs", "hympo's C++ environments with gymnasium's API");
  bind_native<pendulum::PendulumGears>(envs, "PendulumGears",
                                       "hympo_pendulum's hybrid pendulum: a command in [-1, 1] and a torque range "
                                       "(0: +-0.5 N m, 1: +-2 N m); 200 steps");
  bind_native<pendulum::PendulumContinuous>(envs, "Pendulum", "gym's Pendulum-v1: a torque in [-2, 2] N m; 200 steps");
}
