/// @file categorical.hpp
/// Batched per-dimension categoricals. `logits` is L x B where L = sum of the choices; rows
/// offsets[j] .. offsets[j] + choices[j] - 1 belong to discrete dimension j. Discrete actions
/// are a Dd x M integer matrix, with the same state-major layout as the Gaussian samples.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "hympo/core/linkage.hpp"
#include "hympo/core/rng.hpp"
#include "hympo/core/types.hpp"

namespace hympo::categorical {

/// out = log_softmax of every segment of every column of `logits` (max-subtracted).
template <class S>
void log_softmax(const MatrixXT<S>& logits, std::span<const int> choices, std::span<const int> offsets,
                 MatrixXT<S>& out) {
  const std::size_t D = choices.size();
  out.resize(logits.rows(), logits.cols());
  for (Index b = 0; b < logits.cols(); ++b) {
    for (std::size_t j = 0; j < D; ++j) {
      const auto seg = logits.col(b).segment(offsets[j], choices[j]);
      const S m = seg.maxCoeff();
      const S lse = m + std::log((seg.array() - m).exp().sum());
      out.col(b).segment(offsets[j], choices[j]) = seg.array() - lse;
    }
  }
}

/// out(j, b*n + k) ~ Cat(exp(log_probs segment j of column b)), by inverse CDF on one uniform.
/// The CDF of each state is computed once and serves its n samples.
template <class S, class Out>
void sample(const MatrixXT<S>& log_probs, std::span<const int> choices, std::span<const int> offsets, int n, Rng& rng,
            Out& out) {
  const std::size_t D = choices.size();
  // The CDFs of one state, laid out like the logits; on the stack up to 256 logits in all.
  const Index total = log_probs.rows();
  double stack[256];
  std::vector<double> heap;
  double* cdf = stack;
  if (total > 256) {
    heap.resize(static_cast<std::size_t>(total));
    cdf = heap.data();
  }
  for (Index b = 0; b < log_probs.cols(); ++b) {
    for (std::size_t j = 0; j < D; ++j) {
      double acc = 0;
      for (int a = 0; a < choices[j]; ++a) {
        acc += std::exp(static_cast<double>(log_probs(offsets[j] + a, b)));
        cdf[offsets[j] + a] = acc;
      }
    }
    for (int k = 0; k < n; ++k) {
      const Index c = b * n + k;
      for (std::size_t j = 0; j < D; ++j) {
        const double u = rng.uniform();
        // The first a with u < cdf[a], counted without branches (the CDF is nondecreasing, so
        // the entries <= u form a prefix); a u beyond the summed probabilities (rounding) takes
        // the last choice.
        const double* cj = cdf + offsets[j];
        int pick = 0;
        for (int a = 0; a + 1 < choices[j]; ++a) pick += static_cast<int>(u >= cj[a]);
        out(static_cast<Index>(j), c) = pick;
      }
    }
  }
}

/// out(c) (+)= sum_j log_probs(offsets[j] + actions(j, c), c / n).
template <class S, class Actions>
void log_prob(const MatrixXT<S>& log_probs, std::span<const int> offsets, const Actions& actions, int n,
              RowVectorXT<S>& out, bool accumulate) {
  const std::size_t D = offsets.size();
  for (Index c = 0; c < actions.cols(); ++c) {
    const Index b = c / n;
    S acc = 0;
    for (std::size_t j = 0; j < D; ++j) acc += log_probs(offsets[j] + actions(static_cast<Index>(j), c), b);
    out(c) = accumulate ? out(c) + acc : acc;
  }
}

/// out(b) (+)= sum_j H(Cat_j) = -sum_j sum_a p log p (a masked choice, log p = -inf, adds 0).
template <class S>
void entropy(const MatrixXT<S>& log_probs, RowVectorXT<S>& out, bool accumulate) {
  const S ninf = -std::numeric_limits<S>::infinity();
  for (Index b = 0; b < log_probs.cols(); ++b) {
    const auto lp = log_probs.col(b).array();
    const S h = -(lp > ninf).select(lp.exp() * lp, S(0)).sum();
    out(b) = accumulate ? out(b) + h : h;
  }
}

/// The first categorical dimension of column b of `mask` (rows laid out like the logits) whose
/// choices are all masked, or -1.
template <class M>
int all_masked_dimension(const M& mask, Index b, std::span<const int> choices, std::span<const int> offsets) {
  for (std::size_t j = 0; j < choices.size(); ++j) {
    bool any = false;
    for (int a = 0; a < choices[j]; ++a) any = any || mask(offsets[j] + a, b) != 0;
    if (!any) return static_cast<int>(j);
  }
  return -1;
}

/// Sets the masked logits to -inf (`mask`: rows laid out like the logits, a column per state);
/// log_softmax then gives them probability 0, sampling and the mode never pick them, and the
/// KLs and the entropy sum over the valid choices only.
template <class S, class M>
void apply_mask(MatrixXT<S>& logits, const M& mask) {
  const S ninf = -std::numeric_limits<S>::infinity();
  for (Index b = 0; b < logits.cols(); ++b)
    for (Index i = 0; i < logits.rows(); ++i)
      if (mask(i, b) == 0) logits(i, b) = ninf;
}

/// out(j, b) = argmax of segment j of column b (ties: lowest index).
template <class S, class Out>
void mode(const MatrixXT<S>& logits, std::span<const int> choices, std::span<const int> offsets, Out& out) {
  const std::size_t D = choices.size();
  for (Index b = 0; b < logits.cols(); ++b) {
    for (std::size_t j = 0; j < D; ++j) {
      Index best = 0;
      logits.col(b).segment(offsets[j], choices[j]).maxCoeff(&best);
      out(static_cast<Index>(j), b) = static_cast<int>(best);
    }
  }
}

/// out(j, b) = KL(Cat_old,j || Cat_j) at state b, from log-probabilities.
template <class S>
void kl(const MatrixXT<S>& log_probs_old, const MatrixXT<S>& log_probs, std::span<const int> choices,
        std::span<const int> offsets, MatrixXT<S>& out) {
  const std::size_t D = choices.size();
  const S ninf = -std::numeric_limits<S>::infinity();
  out.resize(static_cast<Index>(D), log_probs.cols());
  for (Index b = 0; b < log_probs.cols(); ++b) {
    for (std::size_t j = 0; j < D; ++j) {
      const auto lo = log_probs_old.col(b).segment(offsets[j], choices[j]).array();
      const auto ln = log_probs.col(b).segment(offsets[j], choices[j]).array();
      // A choice masked in the old policy (log p_old = -inf) adds 0: the KL over valid choices.
      out(static_cast<Index>(j), b) = (lo > ninf).select(lo.exp() * (lo - ln), S(0)).sum();
    }
  }
}

#if HYMPO_INSTANTIATIONS
// Compiled once, in the kernels library (core/linkage.hpp, src/hympo_kernels.cpp): float, for the action matrices of
// spaces with 1 to 4 categorical dimensions and of DynamicSpace.
HYMPO_INSTANTIATION template void log_softmax<float>(const MatrixXT<float>&, std::span<const int>, std::span<const int>,
                                                     MatrixXT<float>&);
HYMPO_INSTANTIATION template void kl<float>(const MatrixXT<float>&, const MatrixXT<float>&, std::span<const int>,
                                            std::span<const int>, MatrixXT<float>&);
#define HYMPO_CATEGORICAL_INSTANTIATE(D)                                                               \
  HYMPO_INSTANTIATION template void sample<float, Eigen::Matrix<int, D, Eigen::Dynamic>>(              \
      const MatrixXT<float>&, std::span<const int>, std::span<const int>, int, Rng&,                   \
      Eigen::Matrix<int, D, Eigen::Dynamic>&);                                                         \
  HYMPO_INSTANTIATION template void log_prob<float, Eigen::Matrix<int, D, Eigen::Dynamic>>(            \
      const MatrixXT<float>&, std::span<const int>, const Eigen::Matrix<int, D, Eigen::Dynamic>&, int, \
      RowVectorXT<float>&, bool);                                                                      \
  HYMPO_INSTANTIATION template void mode<float, Eigen::Matrix<int, D, Eigen::Dynamic>>(                \
      const MatrixXT<float>&, std::span<const int>, std::span<const int>, Eigen::Matrix<int, D, Eigen::Dynamic>&);
HYMPO_CATEGORICAL_INSTANTIATE(1)
HYMPO_CATEGORICAL_INSTANTIATE(2)
HYMPO_CATEGORICAL_INSTANTIATE(3)
HYMPO_CATEGORICAL_INSTANTIATE(4)
HYMPO_CATEGORICAL_INSTANTIATE(Eigen::Dynamic)
#undef HYMPO_CATEGORICAL_INSTANTIATE
#endif

}  // namespace hympo::categorical
