/// @file estep.hpp
/// The E-step of MPO on N sampled actions per state: weights w_sk = softmax_k(Q_sk / eta) and
/// the convex temperature dual g(eta) = eta eps + eta mean_s(logsumexp_k(Q_sk/eta) - log N).
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "hympo/core/error.hpp"
#include "hympo/core/linkage.hpp"
#include "hympo/core/types.hpp"
#include "hympo/distributions/hybrid.hpp"
#include "hympo/spaces/action.hpp"

namespace hympo::mpo {

template <class S>
struct EStepResult {
  S dual = 0;       ///< g(eta)
  S dual_grad = 0;  ///< d g / d eta
  S kl_q = 0;       ///< mean_s sum_k w log(N w): KL(q || pi_old) of the sample-based q
};

/// The dual, its derivative and the KL from the per-state sums (log_n: the uniform prior's
/// normaliser, 0 when the sums already include the prior). dg/deta = eps + mean(lse) - log N -
/// mean(sum_k w Q)/eta = eps - KL: formed from the KL, whose per-state terms are shifted by
/// the state's max and so small, not as the difference of two terms of size max Q / eta
/// (which rounds to noise when Q is large and eta near its floor).
template <class S>
EStepResult<S> estep_result(double lse_sum, double kl_sum, double log_n, Index real, S eta, S epsilon) {
  const double e = static_cast<double>(eta);
  const double inv = 1.0 / static_cast<double>(std::max<Index>(real, 1));
  EStepResult<S> r;
  r.dual = static_cast<S>(e * static_cast<double>(epsilon) + e * (lse_sum * inv - log_n));
  r.dual_grad = static_cast<S>(static_cast<double>(epsilon) - kl_sum * inv);
  r.kl_q = static_cast<S>(kl_sum * inv);
  return r;
}

/// q holds S*n values, state-major (column s*n + k); writes the weights (same layout) and
/// returns the dual, its derivative and the realised KL. Accumulates in double for accuracy.
/// `mask` (S values or nullptr for all): a state with mask 0 gets weights 0 and is left out
/// of the means.
template <class S, class Q, class W>
EStepResult<S> estep(const Q& q, Index states, int n, S eta, S epsilon, W& weights, const S* mask = nullptr) {
  hympo::detail::check_dim("mpo::estep", "Q values (size)", q.size(), states * n);
  weights.resize(states * n);
  // Per state: one vectorised exp over its n samples (in S), shifted by the max m; the sums over
  // states accumulate in double, and m is widened before it is scaled. With z = sum_k
  // exp((Q_k - m)/eta): lse = m/eta + log z, and the KL sum_k w_k log(N w_k) = sum_k w_k (Q_k -
  // m)/eta - log z + log N, whose terms are all small.
  double lse_sum = 0, kl_sum = 0;
  const double log_n = std::log(static_cast<double>(n));
  const S inv_eta = S(1) / eta;
  const double inv_eta_d = 1.0 / static_cast<double>(eta);
  Index real = 0;
  for (Index s = 0; s < states; ++s) {
    const auto qs = q.segment(s * n, n).array();
    auto w = weights.segment(s * n, n).array();
    if (mask && mask[s] == S(0)) {
      w.setZero();
      continue;
    }
    ++real;
    const S mx = qs.maxCoeff();
    w = ((qs - mx) * inv_eta).exp();
    const S z = w.sum();
    w /= z;
    const double log_z = std::log(static_cast<double>(z));
    lse_sum += static_cast<double>(mx) * inv_eta_d + log_z;
    kl_sum += static_cast<double>((w * (qs - mx)).sum()) * inv_eta_d - log_z + log_n;
  }
  return estep_result(lse_sum, kl_sum, log_n, real, eta, epsilon);
}

/// As estep(), with a prior over each state's n samples that is not uniform: `log_prior`
/// (states*n, same layout) holds log p_sk, and q_sk ∝ p_sk exp(Q_sk / eta). The exact E-step
/// over small discrete spaces uses it: every joint discrete choice j with each of the N
/// continuous samples k, p = pi_old(j|s) / N. Then g(eta) = eta eps + eta mean_s log sum_k
/// p_sk exp(Q_sk/eta), and the realised KL is KL(q || p).
template <class S, class Q, class W>
EStepResult<S> estep_with_prior(const Q& q, const S* log_prior, Index states, int n, S eta, S epsilon, W& weights,
                                const S* mask = nullptr) {
  hympo::detail::check_dim("mpo::estep", "Q values (size)", q.size(), states * n);
  weights.resize(states * n);
  // In double throughout (a few joint choices per state, scalar loops): a_k = Q_k/eta + log p_k,
  // m = max_k a_k, z = sum_k exp(a_k - m); lse = m + log z and KL(q || p) = sum_k w_k (a_k - m -
  // log p_k) - log z, each term small.
  double lse_sum = 0, kl_sum = 0;
  const double inv_eta = 1.0 / static_cast<double>(eta);
  Index real = 0;
  for (Index s = 0; s < states; ++s) {
    auto w = weights.segment(s * n, n).array();
    if (mask && mask[s] == S(0)) {
      w.setZero();
      continue;
    }
    ++real;
    auto a = [&](int k) {
      return static_cast<double>(q(s * n + k)) * inv_eta + static_cast<double>(log_prior[s * n + k]);
    };
    double mx = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < n; ++k) mx = std::max(mx, a(k));
    double z = 0;
    for (int k = 0; k < n; ++k) z += std::exp(a(k) - mx);
    const double log_z = std::log(z);
    double kl = 0;
    for (int k = 0; k < n; ++k) {
      const double wk = std::exp(a(k) - mx) / z;
      w(k) = static_cast<S>(wk);
      // A masked joint choice (log p = -inf) has weight 0 and adds nothing (0 * (-inf + inf) is NaN).
      if (wk > 0) kl += wk * (a(k) - mx - static_cast<double>(log_prior[s * n + k]));
    }
    lse_sum += mx + log_z;
    kl_sum += kl - log_z;
  }
  return estep_result(lse_sum, kl_sum, 0.0, real, eta, epsilon);
}

/// The exact E-step's samples: each of the N continuous draws of a state (`samples`, N per
/// state) with every joint discrete choice j (mixed radix over the dims), column (s N + k) J + j
/// of `out`, and their log prior log pi_old(j|s) - log N in `log_prior` (`old`: the target
/// policy at those states).
template <ActionSpace Space, class S>
void expand_discrete(const HybridDistribution<Space, S>& old, const ActionBatch<Space, S>& samples, Index states, int N,
                     ActionBatch<Space, S>& out, RowVectorXT<S>& log_prior) {
  const auto& shape = old.shape();
  const int Dc = shape.continuous(), Dd = shape.discrete();
  const Index J = shape.joint_choices();
  const Index M = N * J;
  out.resize(states * M);
  log_prior.resize(states * M);
  const S log_n = static_cast<S>(std::log(static_cast<double>(N)));
  for (Index s = 0; s < states; ++s)
    for (int k = 0; k < N; ++k)
      for (Index j = 0; j < J; ++j) {
        const Index c = (s * N + k) * J + j;
        if (Dc > 0) out.continuous.col(c) = samples.continuous.col(s * N + k);
        Index rest = j;
        S lp = -log_n;
        for (int d = Dd - 1; d >= 0; --d) {
          const int K = shape.choices(static_cast<std::size_t>(d));
          const int choice = static_cast<int>(rest % K);
          rest /= K;
          out.discrete(d, c) = choice;
          lp += old.log_probs(shape.offset(static_cast<std::size_t>(d)) + choice, s);
        }
        log_prior(c) = lp;
      }
}

/// The action penalty's costs (acme's out-of-bounds penalty): out(c) = -||drawn(c) - clipped(c)||
/// for the n sampled actions (N per state); returns the mean violation over the samples of real
/// states (`mask`: one value per state, 0 for padding; nullptr: all real).
template <ActionSpace Space, class S>
double penalty_costs(const ActionBatch<Space, S>& drawn, const ActionBatch<Space, S>& clipped, Index n, int N,
                     const S* mask, RowVectorXT<S>& out) {
  out.resize(n);
  double total = 0;
  Index counted = 0;
  for (Index c = 0; c < n; ++c) {
    S sq = 0;
    for (Index i = 0; i < drawn.continuous_rows(); ++i) {
      const S v = drawn.continuous(i, c) - clipped.continuous(i, c);
      sq += v * v;
    }
    out(c) = -std::sqrt(sq);
    if (mask && mask[c / N] == S(0)) continue;
    total -= static_cast<double>(out(c));
    ++counted;
  }
  return total / static_cast<double>(counted);
}

/// The learner's sampled Q values as estep() reads them: the head of a row of its Q matrix.
using QRow = Eigen::VectorBlock<const Eigen::Block<const MatrixXT<float>, 1, -1, false>, -1>;

#if HYMPO_INSTANTIATIONS
// Compiled once, in the kernels library (core/linkage.hpp, src/hympo_kernels.cpp): the E-steps of the learner's
// sampled Q values and of the action penalty's.
HYMPO_INSTANTIATION template EStepResult<float> estep<float, QRow, RowVectorXT<float>>(const QRow&, Index, int, float,
                                                                                       float, RowVectorXT<float>&,
                                                                                       const float*);
HYMPO_INSTANTIATION template EStepResult<float> estep<float, RowVectorXT<float>, RowVectorXT<float>>(
    const RowVectorXT<float>&, Index, int, float, float, RowVectorXT<float>&, const float*);
HYMPO_INSTANTIATION template EStepResult<float> estep_with_prior<float, QRow, RowVectorXT<float>>(
    const QRow&, const float*, Index, int, float, float, RowVectorXT<float>&, const float*);
HYMPO_INSTANTIATION template EStepResult<float> estep_with_prior<float, RowVectorXT<float>, RowVectorXT<float>>(
    const RowVectorXT<float>&, const float*, Index, int, float, float, RowVectorXT<float>&, const float*);
#endif

}  // namespace hympo::mpo
