/// @file estep.hpp
/// The E-step of MPO on N sampled actions per state: weights w_sk = softmax_k(Q_sk / eta) and
/// the convex temperature dual g(eta) = eta eps + eta mean_s(logsumexp_k(Q_sk/eta) - log N).
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <cmath>

#include "hympo/core/error.hpp"
#include "hympo/core/types.hpp"

namespace hympo::mpo {

template <class S>
struct EStepResult {
  S dual = 0;       ///< g(eta)
  S dual_grad = 0;  ///< d g / d eta
  S kl_q = 0;       ///< mean_s sum_k w log(N w): KL(q || pi_old) of the sample-based q
};

/// q holds S*n values, state-major (column s*n + k); writes the weights (same layout) and
/// returns the dual, its derivative and the realised KL. Accumulates in double for accuracy.
/// `mask` (S values or nullptr for all): a state with mask 0 gets weights 0 and is left out
/// of the means.
template <class S, class Q, class W>
EStepResult<S> estep(const Q& q, Index states, int n, S eta, S epsilon, W& weights, const S* mask = nullptr) {
  hympo::detail::check_dim("mpo::estep", "Q values (size)", q.size(), states * n);
  weights.resize(states * n);
  // Per state: one vectorised exp over its n samples (in S), shifted by the max; the sums over
  // states accumulate in double. log(N w_k) = Q_k/eta - lse + log N needs no extra log.
  double lse_sum = 0, wq_sum = 0, kl_sum = 0;
  const double log_n = std::log(static_cast<double>(n));
  const S inv_eta = S(1) / eta;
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
    const double lse = static_cast<double>(mx * inv_eta) + std::log(static_cast<double>(z));
    const double wq = static_cast<double>((w * qs).sum());
    lse_sum += lse;
    wq_sum += wq;
    kl_sum += wq * static_cast<double>(inv_eta) - lse + log_n;  // sum_k w_k (Q_k/eta - lse + log N)
  }
  const double e = static_cast<double>(eta);
  const double inv = 1.0 / static_cast<double>(std::max<Index>(real, 1));
  EStepResult<S> r;
  r.dual = static_cast<S>(e * static_cast<double>(epsilon) + e * (lse_sum * inv - log_n));
  r.dual_grad = static_cast<S>(static_cast<double>(epsilon) + (lse_sum * inv - log_n) - wq_sum * inv / e);
  r.kl_q = static_cast<S>(kl_sum * inv);
  return r;
}

}  // namespace hympo::mpo
