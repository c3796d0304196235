/// @file gaussian.hpp
/// Batched diagonal Gaussians: one distribution per column of `mean` / `std` (Dc x B).
/// Actions drawn for N samples per state are laid out state-major: column b*N + k is sample k
/// of state b. Nothing here allocates: outputs are written into caller-sized matrices.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "hympo/core/error.hpp"
#include "hympo/core/linkage.hpp"
#include "hympo/core/rng.hpp"
#include "hympo/core/types.hpp"

namespace hympo::gaussian {

/// log(2*pi).
inline constexpr double log_2pi = 1.8378770664093454835606594728112;

/// softplus(x) = log(1 + e^x), computed without overflow.
template <class S>
S softplus(S x) {
  return x > S(20) ? x : (x < S(-20) ? std::exp(x) : std::log1p(std::exp(x)));
}
/// d softplus / dx = sigmoid(x).
template <class S>
S sigmoid(S x) {
  return x >= S(0) ? S(1) / (S(1) + std::exp(-x)) : std::exp(x) / (S(1) + std::exp(x));
}
/// Inverse of softplus for y > 0: log(e^y - 1).
template <class S>
S softplus_inverse(S y) {
  return y > S(20) ? y : std::log(std::expm1(y));
}

/// Fills eps[0..count) with standard normals: Box-Muller on pairs of 24-bit uniforms in (0, 1),
/// with SIMD log/sqrt/sin/cos in S (the scalar double version was ~5% of a small learner step).
/// Tails reach sqrt(-2 ln 2^-25) ~ 5.9 sigma, plenty for exploration noise.
template <class S>
void standard_normals(Rng& rng, S* eps, Index count) {
  constexpr Index chunk = 128;  // pairs per chunk, on the stack
  alignas(64) S u1[chunk], u2[chunk], c1[chunk], s1[chunk];
  for (Index done = 0; done < count;) {
    const Index pairs = std::min<Index>(chunk, (count - done + 1) / 2);
    for (Index p = 0; p < pairs; ++p) {
      const std::uint64_t r = rng.next_u64();
      u1[p] = (static_cast<S>(r >> 40) + S(0.5)) * static_cast<S>(0x1.0p-24);    // (0, 1)
      u2[p] = static_cast<S>((r >> 16) & 0xFFFFFF) * static_cast<S>(0x1.0p-24);  // [0, 1)
    }
    using A = Eigen::Map<Eigen::Array<S, Eigen::Dynamic, 1>>;
    A a1(u1, pairs), a2(u2, pairs), zc(c1, pairs), zs(s1, pairs);
    a1 = (S(-2) * a1.log()).sqrt();
    a2 *= static_cast<S>(2 * std::numbers::pi);
    zc = a1 * a2.cos();
    zs = a1 * a2.sin();
    for (Index p = 0; p < pairs && done < count; ++p) {
      eps[done++] = zc(p);
      if (done < count) eps[done++] = zs(p);
    }
  }
}

/// out(:, b*n + k) = mean(:, b) + std(:, b) * eps, eps ~ N(0, I). `out` must be Dc x (B*n).
template <class S, class Out>
void sample(const MatrixXT<S>& mean, const MatrixXT<S>& std, int n, Rng& rng, Out& out) {
  const Index d = mean.rows();
  const Index total = d * mean.cols() * n;
  hympo::detail::check_dim("gaussian::sample", "out (rows)", out.rows(), d);
  hympo::detail::check_dim("gaussian::sample", "out (columns)", out.cols(), mean.cols() * n);
  S* eps = out.data();  // out is a plain column-major Dc x (B*n) matrix: fill it with eps first
  standard_normals(rng, eps, total);
  for (Index b = 0; b < mean.cols(); ++b) {
    for (int k = 0; k < n; ++k) {
      const Index c = b * n + k;
      for (Index i = 0; i < d; ++i) out(i, c) = mean(i, b) + std(i, b) * out(i, c);
    }
  }
}

/// out(c) (+)= sum_i log N(actions(i, c); mean(i, c / n), std(i, c / n)).
template <class S, class Actions>
void log_prob(const MatrixXT<S>& mean, const MatrixXT<S>& std, const Actions& actions, int n, RowVectorXT<S>& out,
              bool accumulate) {
  const Index d = mean.rows();
  Index cached = -1;
  S norm = 0;  // sum_i log sigma_i + log(2 pi)/2, computed once per state
  for (Index c = 0; c < actions.cols(); ++c) {
    const Index b = c / n;
    if (b != cached) {
      norm = 0;
      for (Index i = 0; i < d; ++i) norm += std::log(std(i, b)) + S(0.5 * log_2pi);
      cached = b;
    }
    S acc = -norm;
    for (Index i = 0; i < d; ++i) {
      const S z = (actions(i, c) - mean(i, b)) / std(i, b);
      acc += S(-0.5) * z * z;
    }
    out(c) = accumulate ? out(c) + acc : acc;
  }
}

/// out(b) (+)= sum_i 0.5 * log(2 pi e std(i, b)^2).
template <class S>
void entropy(const MatrixXT<S>& std, RowVectorXT<S>& out, bool accumulate) {
  for (Index b = 0; b < std.cols(); ++b) {
    S acc = 0;
    for (Index i = 0; i < std.rows(); ++i) acc += S(0.5 * (log_2pi + 1.0)) + std::log(std(i, b));
    out(b) = accumulate ? out(b) + acc : acc;
  }
}

/// Mean part of the decoupled KL: out(i, b) = (mu - mu_old)^2 / (2 sigma_old^2).
template <class S>
void kl_mean(const MatrixXT<S>& mu_old, const MatrixXT<S>& sigma_old, const MatrixXT<S>& mu, MatrixXT<S>& out) {
  out = (mu - mu_old).cwiseQuotient(sigma_old).array().square().matrix() * S(0.5);
}

/// Std part of the decoupled KL: out(i, b) = log(sigma / sigma_old) + sigma_old^2 / (2 sigma^2) - 1/2.
template <class S>
void kl_std(const MatrixXT<S>& sigma_old, const MatrixXT<S>& sigma, MatrixXT<S>& out) {
  out = ((sigma.array() / sigma_old.array()).log() + S(0.5) * (sigma_old.array() / sigma.array()).square() - S(0.5))
            .matrix();
}

/// Full KL(N(mu_old, sigma_old) || N(mu, sigma)) per dimension (for diagnostics and tests).
template <class S>
void kl_full(const MatrixXT<S>& mu_old, const MatrixXT<S>& sigma_old, const MatrixXT<S>& mu, const MatrixXT<S>& sigma,
             MatrixXT<S>& out) {
  out = ((sigma.array() / sigma_old.array()).log() +
         (sigma_old.array().square() + (mu_old - mu).array().square()) / (S(2) * sigma.array().square()) - S(0.5))
            .matrix();
}

#if HYMPO_INSTANTIATIONS
// Compiled once, in the kernels library (core/linkage.hpp, src/hympo_kernels.cpp): float, and the action types of
// spaces with 1 to 4 continuous dimensions and of DynamicSpace.
HYMPO_INSTANTIATION template void standard_normals<float>(Rng&, float*, Index);
HYMPO_INSTANTIATION template void kl_mean<float>(const MatrixXT<float>&, const MatrixXT<float>&, const MatrixXT<float>&,
                                                 MatrixXT<float>&);
HYMPO_INSTANTIATION template void kl_std<float>(const MatrixXT<float>&, const MatrixXT<float>&, MatrixXT<float>&);
#define HYMPO_GAUSSIAN_INSTANTIATE(D)                                                                       \
  HYMPO_INSTANTIATION template void sample<float, Eigen::Matrix<float, D, Eigen::Dynamic>>(                 \
      const MatrixXT<float>&, const MatrixXT<float>&, int, Rng&, Eigen::Matrix<float, D, Eigen::Dynamic>&); \
  HYMPO_INSTANTIATION template void log_prob<float, Eigen::Matrix<float, D, Eigen::Dynamic>>(               \
      const MatrixXT<float>&, const MatrixXT<float>&, const Eigen::Matrix<float, D, Eigen::Dynamic>&, int,  \
      RowVectorXT<float>&, bool);
HYMPO_GAUSSIAN_INSTANTIATE(1)
HYMPO_GAUSSIAN_INSTANTIATE(2)
HYMPO_GAUSSIAN_INSTANTIATE(3)
HYMPO_GAUSSIAN_INSTANTIATE(4)
HYMPO_GAUSSIAN_INSTANTIATE(Eigen::Dynamic)
#undef HYMPO_GAUSSIAN_INSTANTIATE
#endif

}  // namespace hympo::gaussian
