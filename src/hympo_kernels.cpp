// SPDX-License-Identifier: Apache-2.0
// hympo's compiled part (CMake target hympo::kernels). Translation units compiled with
// HYMPO_COMPILED_KERNELS link from here instead of compiling again:
// - the float instantiations that the headers list in their `#if HYMPO_INSTANTIATIONS` blocks
//   (core/linkage.hpp), declarations there and definitions here: the GEMM (with Eigen's blocked
//   kernels), the layers, the MLP torso, Adam, the E-step, Retrace and the distributions' helpers;
// - the one definition of the cold non-template functions that the headers otherwise define
//   inline (core/linkage.hpp): configuration checks, file and checkpoint I/O, the CSV curve and
//   progress line, the thread pool's set-up.
// Compile this file with the same -march (and Eigen configuration) as the program: the GEMM's
// inline namespace names the instruction set, so a mismatch is a link error naming it
// (include/hympo/nn/gemm.hpp).
#define HYMPO_KERNELS_SOURCE
#include "hympo/agent/actor.hpp"
#include "hympo/agent/callbacks.hpp"
#include "hympo/agent/config.hpp"
#include "hympo/agent/options.hpp"
#include "hympo/core/error.hpp"
#include "hympo/core/file.hpp"
#include "hympo/distributions/categorical.hpp"
#include "hympo/distributions/gaussian.hpp"
#include "hympo/env/env.hpp"
#include "hympo/mpo/config.hpp"
#include "hympo/mpo/estep.hpp"
#include "hympo/mpo/retrace.hpp"
#include "hympo/mpo/threads.hpp"
#include "hympo/nn/adam.hpp"
#include "hympo/nn/gemm.hpp"
#include "hympo/nn/layer_norm.hpp"
#include "hympo/nn/linear.hpp"
#include "hympo/nn/mlp.hpp"
#include "hympo/nn/thread_pool.hpp"
#include "hympo/spaces/normalizer.hpp"
