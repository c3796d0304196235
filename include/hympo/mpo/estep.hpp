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
template <class S, class Q, class W>
EStepResult<S> estep(const Q& q, Index states, int n, S eta, S epsilon, W& weights) {
  hympo::detail::check_dim("mpo::estep", "Q values (size)", q.size(), states * n);
  weights.resize(states * n);
  double lse_sum = 0, wq_sum = 0, kl_sum = 0;
  const double log_n = std::log(static_cast<double>(n));
  const double e = static_cast<double>(eta);
  for (Index s = 0; s < states; ++s) {
    const Index o = s * n;
    double mx = -INFINITY;
    for (int k = 0; k < n; ++k) mx = std::max(mx, static_cast<double>(q(o + k)) / e);
    double z = 0;
    for (int k = 0; k < n; ++k) z += std::exp(static_cast<double>(q(o + k)) / e - mx);
    const double lse = mx + std::log(z);
    lse_sum += lse;
    for (int k = 0; k < n; ++k) {
      const double lw = static_cast<double>(q(o + k)) / e - lse;
      const double w = std::exp(lw);
      weights(o + k) = static_cast<S>(w);
      wq_sum += w * static_cast<double>(q(o + k));
      kl_sum += w * (lw + log_n);
    }
  }
  const double inv = 1.0 / static_cast<double>(states);
  EStepResult<S> r;
  r.dual = static_cast<S>(e * static_cast<double>(epsilon) + e * (lse_sum * inv - log_n));
  r.dual_grad = static_cast<S>(static_cast<double>(epsilon) + (lse_sum * inv - log_n) - wq_sum * inv / e);
  r.kl_q = static_cast<S>(kl_sum * inv);
  return r;
}

}  // namespace hympo::mpo
