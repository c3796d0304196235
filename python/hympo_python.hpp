// SPDX-License-Identifier: Apache-2.0
// The Python module `hympo` (pybind11), for the action spaces a module is built with:
// define_module(m, registry) binds AgentConfig, TrainOptions, TrainResult, Agent and
// PolicyRunner; hympo_module.cpp (or a user's module, CMake's hympo_add_python_module) names
// the spaces. A Python environment is any object with gymnasium's reset/step; learning runs
// with the GIL released, and the environment's calls take it. The pieces, in bindings/:
//   spaces.hpp        Space<C, K...> and the names the others use
//   config.hpp        AgentConfig and TrainOptions as Python classes
//   conversions.hpp   observations and actions between Python and hympo
//   action_layout.hpp a gymnasium action space onto hympo's dims, and actions back in its structure
//   environments.hpp  Python environments (PyEnv) and hympo's C++ ones (bind_native)
//   callbacks.hpp     a Python callable as a training callback
//   agent.hpp         the agent and the policy runner of one space behind AnyAgent / AnyRunner
//   registry.hpp      one Entry per space (each can compile in its own translation unit)
//   module.hpp        define_module: the module's classes and functions over a registry
#pragma once

#include "bindings/module.hpp"
