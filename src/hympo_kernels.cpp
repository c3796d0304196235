// SPDX-License-Identifier: Apache-2.0
// hympo's compiled part (CMake target hympo::kernels). Translation units compiled with
// HYMPO_COMPILED_KERNELS link from here instead of compiling again:
// - the explicit instantiations they declare `extern template`: the GEMM (with Eigen's blocked
//   kernels), the layers, the MLP torso's construction and backward pass, and the E-step, all
//   for float;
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
template const MatrixXT<float>& Mlp<float>::forward<MatrixXT<float>>(const Parameters<float>&, const MatrixXT<float>&);
template const MatrixXT<float>& Mlp<float>::forward<Eigen::Block<const MatrixXT<float>, -1, -1, true>>(
    const Parameters<float>&, const Eigen::Block<const MatrixXT<float>, -1, -1, true>&);
template void Mlp<float>::backward<MatrixXT<float>>(Parameters<float>&, const MatrixXT<float>&, MatrixXT<float>*);
template void Mlp<float>::backward<Eigen::Block<const MatrixXT<float>, -1, -1, true>>(
    Parameters<float>&, const Eigen::Block<const MatrixXT<float>, -1, -1, true>&, MatrixXT<float>*);

template class Adam<float>;
template void Adam<float>::step<VectorXT<float>&, VectorXT<float>>(VectorXT<float>&, const VectorXT<float>&);
}  // namespace hympo::nn

namespace hympo::gaussian {
template void standard_normals<float>(Rng&, float*, Index);
template void kl_mean<float>(const MatrixXT<float>&, const MatrixXT<float>&, const MatrixXT<float>&, MatrixXT<float>&);
template void kl_std<float>(const MatrixXT<float>&, const MatrixXT<float>&, MatrixXT<float>&);
#define HYMPO_GAUSSIAN_INSTANTIATE(D)                                                                       \
  template void sample<float, Eigen::Matrix<float, D, Eigen::Dynamic>>(                                     \
      const MatrixXT<float>&, const MatrixXT<float>&, int, Rng&, Eigen::Matrix<float, D, Eigen::Dynamic>&); \
  template void log_prob<float, Eigen::Matrix<float, D, Eigen::Dynamic>>(                                   \
      const MatrixXT<float>&, const MatrixXT<float>&, const Eigen::Matrix<float, D, Eigen::Dynamic>&, int,  \
      RowVectorXT<float>&, bool);
HYMPO_GAUSSIAN_INSTANTIATE(1)
HYMPO_GAUSSIAN_INSTANTIATE(2)
HYMPO_GAUSSIAN_INSTANTIATE(3)
HYMPO_GAUSSIAN_INSTANTIATE(4)
}  // namespace hympo::gaussian

namespace hympo::categorical {
#define HYMPO_CATEGORICAL_INSTANTIATE(D)                                                                            \
  template void log_softmax<float, D>(const MatrixXT<float>&, const std::array<int, D>&, const std::array<int, D>&, \
                                      MatrixXT<float>&);                                                            \
  template void sample<float, D, Eigen::Matrix<int, D, Eigen::Dynamic>>(                                            \
      const MatrixXT<float>&, const std::array<int, D>&, const std::array<int, D>&, int, Rng&,                      \
      Eigen::Matrix<int, D, Eigen::Dynamic>&);                                                                      \
  template void log_prob<float, D, Eigen::Matrix<int, D, Eigen::Dynamic>>(                                          \
      const MatrixXT<float>&, const std::array<int, D>&, const Eigen::Matrix<int, D, Eigen::Dynamic>&, int,         \
      RowVectorXT<float>&, bool);                                                                                   \
  template void mode<float, D, Eigen::Matrix<int, D, Eigen::Dynamic>>(                                              \
      const MatrixXT<float>&, const std::array<int, D>&, const std::array<int, D>&,                                 \
      Eigen::Matrix<int, D, Eigen::Dynamic>&);                                                                      \
  template void kl<float, D>(const MatrixXT<float>&, const MatrixXT<float>&, const std::array<int, D>&,             \
                             const std::array<int, D>&, MatrixXT<float>&);
HYMPO_CATEGORICAL_INSTANTIATE(1)
HYMPO_CATEGORICAL_INSTANTIATE(2)
HYMPO_CATEGORICAL_INSTANTIATE(3)
HYMPO_CATEGORICAL_INSTANTIATE(4)
}  // namespace hympo::categorical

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

namespace hympo::mpo {
template void retrace_targets<float, RowVectorXT<float>, RowVectorXT<float>, RowVectorXT<float>>(
    Index, Index, const RowVectorXT<float>&, const RowVectorXT<float>&, const RowVectorXT<float>&,
    const RowVectorXT<float>&, const RowVectorXT<float>&, const RowVectorXT<float>&, const RowVectorXT<float>&, float,
    float, RowVectorXT<float>&);
}  // namespace hympo::mpo
