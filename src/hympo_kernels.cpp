// SPDX-License-Identifier: Apache-2.0
// hympo's compiled kernels (CMake target hympo::kernels): the explicit instantiations that
// translation units compiled with HYMPO_COMPILED_KERNELS declare `extern template` and link
// from here instead of compiling them again. Compile this file with the same -march (and
// Eigen configuration) as the program: the kernels' inline namespace names the instruction
// set, so a mismatch is a link error naming it (include/hympo/nn/gemm.hpp).
#include "hympo/nn/gemm.hpp"

namespace hympo::nn {
template void gemm<float>(bool, bool, Index, Index, Index, float, const float*, Index, const float*, Index, float*,
                          Index, GemmWorkspace<float>&);
}  // namespace hympo::nn
