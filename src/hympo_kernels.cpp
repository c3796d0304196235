// SPDX-License-Identifier: Apache-2.0
// hympo's compiled kernels (CMake target hympo::kernels): the explicit instantiations that
// translation units compiled with HYMPO_COMPILED_KERNELS declare `extern template` and link
// from here instead of compiling them again: the GEMM (with Eigen's blocked kernels), the
// layers, the MLP torso's construction and backward pass, and the E-step, all for float. Compile this
// file with the same -march (and Eigen configuration) as the program: the GEMM's inline
// namespace names the instruction set, so a mismatch is a link error naming it
// (include/hympo/nn/gemm.hpp).
#include "hympo/mpo/estep.hpp"
#include "hympo/nn/gemm.hpp"
#include "hympo/nn/layer_norm.hpp"
#include "hympo/nn/linear.hpp"
#include "hympo/nn/mlp.hpp"

namespace hympo::nn {
template void gemm<float>(bool, bool, Index, Index, Index, float, const float*, Index, const float*, Index, float*,
                          Index, GemmWorkspace<float>&);

template class LayerNorm<float>;
template void LayerNorm<float>::forward_block<true, true>(const Parameters<float>&, float*, Index, float*, Index, Index,
                                                          float*) const;
template void LayerNorm<float>::forward_block<true, false>(const Parameters<float>&, float*, Index, float*, Index,
                                                           Index, float*) const;

template class Linear<float>;
template void Linear<float>::backward<MatrixXT<float>, MatrixXT<float>>(Parameters<float>&, const MatrixXT<float>&,
                                                                        const MatrixXT<float>&, MatrixXT<float>*,
                                                                        ThreadPool*, GemmWorkspace<float>*) const;
template void Linear<float>::backward<Eigen::Block<const MatrixXT<float>, -1, -1, true>, MatrixXT<float>>(
    Parameters<float>&, const Eigen::Block<const MatrixXT<float>, -1, -1, true>&, const MatrixXT<float>&,
    MatrixXT<float>*, ThreadPool*, GemmWorkspace<float>*) const;

template class Mlp<float>;
}  // namespace hympo::nn

namespace hympo::mpo {
template EStepResult<float> estep<float, QRow, RowVectorXT<float>>(const QRow&, Index, int, float, float,
                                                                   RowVectorXT<float>&, const float*);
template EStepResult<float> estep<float, RowVectorXT<float>, RowVectorXT<float>>(const RowVectorXT<float>&, Index, int,
                                                                                 float, float, RowVectorXT<float>&,
                                                                                 const float*);
template EStepResult<float> estep_with_prior<float, QRow, RowVectorXT<float>>(const QRow&, const float*, Index, int,
                                                                              float, float, RowVectorXT<float>&,
                                                                              const float*);
template EStepResult<float> estep_with_prior<float, RowVectorXT<float>, RowVectorXT<float>>(
    const RowVectorXT<float>&, const float*, Index, int, float, float, RowVectorXT<float>&, const float*);
}  // namespace hympo::mpo
