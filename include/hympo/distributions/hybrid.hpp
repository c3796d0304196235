/// @file hybrid.hpp
/// `HybridDistribution<Space>`: B independent hybrid policies pi(a|s_b) = prod_i N(mu_i, sigma_i)
/// * prod_j Cat_j(softmax(logits_j)), one per column, with sampling, log-probabilities, entropy,
/// mode, the decoupled KLs of Hybrid MPO and the gradients the M-step needs.
///
/// Parameterisation: sigma = softplus(std_raw) + min_std, log-probs = log_softmax(logits).
/// Sampled actions use the state-major layout (column b*n + k = sample k of state b).
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cmath>
#include <cstddef>
#include <string>

#include "hympo/core/error.hpp"
#include "hympo/core/rng.hpp"
#include "hympo/core/types.hpp"
#include "hympo/distributions/categorical.hpp"
#include "hympo/distributions/gaussian.hpp"
#include "hympo/spaces/action.hpp"
#include "hympo/spaces/hybrid.hpp"
#include "hympo/spaces/shape.hpp"

namespace hympo {

template <ActionSpace Space, class S = Scalar>
class HybridDistribution {
 public:
  using space = Space;
  using scalar = S;
  static constexpr int Dc = Space::continuous_dims;  ///< Dynamic (-1) for DynamicSpace: use shape()
  static constexpr int Dd = Space::discrete_dims;
  static constexpr int L = Space::logits_dims;

  MatrixXT<S> mean;       ///< Dc x B
  MatrixXT<S> std_raw;    ///< Dc x B, pre-activation of sigma
  MatrixXT<S> std;        ///< Dc x B, softplus(std_raw) + min_std (set by update())
  MatrixXT<S> logits;     ///< L x B
  MatrixXT<S> log_probs;  ///< L x B, log_softmax of each segment (set by update())
  S min_std = S(0);

  HybridDistribution() = default;
  explicit HybridDistribution(Index states, S min_std_ = S(0)) : min_std(min_std_) { resize(states); }
  /// DynamicSpace's constructor (a compile-time space checks that the shape is its own).
  HybridDistribution(const ShapeOf<Space>& shape, Index states, S min_std_ = S(0)) : min_std(min_std_), shape_(shape) {
    resize(states);
  }

  const ShapeOf<Space>& shape() const { return shape_; }
  /// Sets the sizes (DynamicSpace; a compile-time space's are fixed) and empties the distribution.
  void set_shape(const ShapeOf<Space>& shape) {
    shape_ = shape;
    resize(0);
  }

  void resize(Index states) {
    const Index dc = shape_.continuous(), l = shape_.logits();
    mean.resize(dc, states);
    std_raw.resize(dc, states);
    std.resize(dc, states);
    logits.resize(l, states);
    log_probs.resize(l, states);
  }
  Index states() const { return shape_.continuous() > 0 ? mean.cols() : logits.cols(); }

  /// Recomputes `std` and `log_probs` from `std_raw` and `logits`.
  void update() {
    const Index dc = shape_.continuous();
    if (dc > 0) {
      std.resize(dc, std_raw.cols());
      for (Index c = 0; c < std_raw.cols(); ++c)
        for (Index i = 0; i < dc; ++i) std(i, c) = gaussian::softplus(std_raw(i, c)) + min_std;
    }
    if (shape_.discrete() > 0) categorical::log_softmax(logits, shape_.choice_list(), shape_.offsets(), log_probs);
  }

  /// n actions per state into `out` (resized to B*n columns): continuous part first, then discrete.
  void sample(Rng& rng, int n, ActionBatch<Space, S>& out) const {
    out.resize(states() * n);
    if (shape_.continuous() > 0) gaussian::sample(mean, std, n, rng, out.continuous);
    if (shape_.discrete() > 0)
      categorical::sample(log_probs, shape_.choice_list(), shape_.offsets(), n, rng, out.discrete);
  }

  /// out(c) = log pi(actions(c) | state c / n), the sum over all factors.
  void log_prob(const ActionBatch<Space, S>& actions, int n, RowVectorXT<S>& out) const {
    hympo::detail::check_dim("HybridDistribution::log_prob", "actions (columns)", actions.cols(), states() * n);
    out.resize(actions.cols());
    out.setZero();
    if (shape_.continuous() > 0) gaussian::log_prob(mean, std, actions.continuous, n, out, true);
    if (shape_.discrete() > 0) categorical::log_prob(log_probs, shape_.offsets(), actions.discrete, n, out, true);
  }

  /// out(b) = entropy of the whole factorised distribution at state b.
  void entropy(RowVectorXT<S>& out) const {
    out.resize(states());
    out.setZero();
    if (shape_.continuous() > 0) gaussian::entropy(std, out, true);
    if (shape_.discrete() > 0) categorical::entropy(log_probs, out, true);
  }

  /// Throws NumericalError (naming the environment, `who` and the logit) when a categorical
  /// logit is not finite: the argmax and the sampler would silently return choice 0. The
  /// continuous part is checked where the action is formed (clip_to_bounds refuses a NaN
  /// entry). Allocation-free unless it throws.
  void check_logits(const std::string& name, const char* who) const {
    for (Index c = 0; c < logits.cols(); ++c)
      for (Index i = 0; i < logits.rows(); ++i)
        if (const double v = static_cast<double>(logits(i, c)); !std::isfinite(v))
          throw NumericalError(name + ": " + who + ": categorical logit[" + std::to_string(i) + "] is " +
                               (std::isnan(v) ? "NaN"
                                : v > 0       ? "+inf"
                                              : "-inf") +
                               " (the policy's parameters or its input are not finite)");
  }

  /// Masks the categorical choices: `m` has a row per logit and a column per state (1 valid,
  /// 0 invalid); an empty `m` masks nothing. The masked logits become -inf and the
  /// log-probabilities are recomputed, so sampling, the mode, log-probabilities, the KLs and
  /// the entropy all see the valid choices only. Throws DimensionError for a mask of another
  /// size and EnvironmentError (naming `who`, the state and the dimension) when every choice of
  /// a dimension is masked. Allocation-free unless it throws. Call it after check_logits().
  template <class M>
  void mask(const M& m, const char* who = "HybridDistribution::mask") {
    if (m.size() == 0) return;
    hympo::detail::check_dim(who, "action mask (rows)", m.rows(), logits.rows());
    hympo::detail::check_dim(who, "action mask (columns)", m.cols(), logits.cols());
    for (Index b = 0; b < m.cols(); ++b)
      if (const int j = categorical::all_masked_dimension(m, b, shape_.choice_list(), shape_.offsets()); j >= 0)
        throw EnvironmentError(std::string(who) + ": every choice of categorical dimension " + std::to_string(j) +
                               " is masked (state " + std::to_string(b) + "); a state needs a valid choice in each");
    categorical::apply_mask(logits, m);
    categorical::log_softmax(logits, shape_.choice_list(), shape_.offsets(), log_probs);
  }

  /// The mode of each state's distribution: the mean and the argmax of each categorical.
  void mode(ActionBatch<Space, S>& out) const {
    out.resize(states());
    if (shape_.continuous() > 0) out.continuous = mean;
    if (shape_.discrete() > 0) categorical::mode(logits, shape_.choice_list(), shape_.offsets(), out.discrete);
  }

 private:
  [[no_unique_address]] ShapeOf<Space> shape_{};
};

/// Gradients with respect to a HybridDistribution's parameters (same shapes).
template <ActionSpace Space, class S = Scalar>
struct DistributionGrad {
  MatrixXT<S> mean, std, std_raw, logits;
  [[no_unique_address]] ShapeOf<Space> shape{};  ///< DynamicSpace: set before resize()
  void resize(Index states) {
    mean.resize(shape.continuous(), states);
    std.resize(shape.continuous(), states);
    std_raw.resize(shape.continuous(), states);
    logits.resize(shape.logits(), states);
  }
  void set_zero() {
    mean.setZero();
    std.setZero();
    std_raw.setZero();
    logits.setZero();
  }
};

/// The three terms of the decoupled weighted log-likelihood (each already summed over states).
template <class S>
struct WeightedLogLik {
  S mean = 0;         ///< sum_b sum_k w_bk log N(a_bk; mu_b, sigma_old_b)
  S std = 0;          ///< sum_b sum_k w_bk log N(a_bk; mu_old_b, sigma_b)
  S categorical = 0;  ///< sum_b sum_k w_bk sum_j log Cat_j(a_bk; logits_b)
};

/// Decoupled weighted log-likelihood of n sampled actions per state under the current
/// distribution `cur` with the other half of the Gaussian taken from `old` (the policy that
/// produced the samples):  N(mu, sigma_old) trains the mean, N(mu_old, sigma) the std.
/// Adds `scale` times its gradient to grad.mean, grad.std and grad.logits; returns the values.
template <ActionSpace Space, class S>
WeightedLogLik<S> weighted_log_likelihood(const HybridDistribution<Space, S>& old,
                                          const HybridDistribution<Space, S>& cur, const ActionBatch<Space, S>& actions,
                                          int n, const RowVectorXT<S>& weights, S scale,
                                          DistributionGrad<Space, S>& grad) {
  const auto& shape = cur.shape();
  const Index dc = shape.continuous(), dd = shape.discrete();
  const Index B = cur.states();
  hympo::detail::check_dim("weighted_log_likelihood", "actions (columns)", actions.cols(), B * n);
  hympo::detail::check_dim("weighted_log_likelihood", "weights (columns)", weights.cols(), B * n);
  WeightedLogLik<S> v;
  const S half_log_2pi = S(0.5 * gaussian::log_2pi);
  for (Index b = 0; b < B; ++b) {
    // Per dimension, then per sample: each gradient entry adds its samples in order k = 0..n-1.
    for (Index i = 0; i < dc; ++i) {
      const S so = old.std(i, b), s = cur.std(i, b);
      const S log_so = std::log(so), log_s = std::log(s);  // per state, not per sample
      for (int k = 0; k < n; ++k) {
        const Index c = b * n + k;
        const S w = weights(c);
        const S a = actions.continuous(i, c);
        const S dm = a - cur.mean(i, b);  // mean term: N(a; mu, sigma_old)
        const S ds = a - old.mean(i, b);  // std term:  N(a; mu_old, sigma)
        v.mean += w * (S(-0.5) * dm * dm / (so * so) - log_so - half_log_2pi);
        v.std += w * (S(-0.5) * ds * ds / (s * s) - log_s - half_log_2pi);
        grad.mean(i, b) += scale * w * dm / (so * so);
        grad.std(i, b) += scale * w * (ds * ds / (s * s * s) - S(1) / s);
      }
    }
    if (dd > 0) {
      S w_sum = 0;  // the softmax part of d log Cat / d logits is -p per unit weight: once per state
      for (int k = 0; k < n; ++k) {
        const Index c = b * n + k;
        const S w = weights(c);
        w_sum += w;
        for (std::size_t j = 0; j < static_cast<std::size_t>(dd); ++j) {
          const Index off = shape.offset(j);
          const int a = actions.discrete(static_cast<Index>(j), c);
          v.categorical += w * cur.log_probs(off + a, b);
          grad.logits(off + a, b) += scale * w;
        }
      }
      for (std::size_t j = 0; j < static_cast<std::size_t>(dd); ++j) {
        const Index off = shape.offset(j);
        for (int q = 0; q < shape.choices(j); ++q)
          grad.logits(off + q, b) -= scale * w_sum * std::exp(cur.log_probs(off + q, b));
      }
    }
  }
  return v;
}

/// KL_mu per dimension and state (Dc x B): (mu - mu_old)^2 / (2 sigma_old^2).
template <ActionSpace Space, class S>
void kl_mean(const HybridDistribution<Space, S>& old, const HybridDistribution<Space, S>& cur, MatrixXT<S>& out) {
  gaussian::kl_mean(old.mean, old.std, cur.mean, out);
}

/// KL_sigma per dimension and state (Dc x B): log(sigma/sigma_old) + sigma_old^2/(2 sigma^2) - 1/2.
template <ActionSpace Space, class S>
void kl_std(const HybridDistribution<Space, S>& old, const HybridDistribution<Space, S>& cur, MatrixXT<S>& out) {
  gaussian::kl_std(old.std, cur.std, out);
}

/// KL(Cat_old,j || Cat_j) per discrete dimension and state (Dd x B).
template <ActionSpace Space, class S>
void kl_categorical(const HybridDistribution<Space, S>& old, const HybridDistribution<Space, S>& cur,
                    MatrixXT<S>& out) {
  categorical::kl(old.log_probs, cur.log_probs, cur.shape().choice_list(), cur.shape().offsets(), out);
}

/// grad.mean(i, b) += coeff(i) * d KL_mu(i, b) / d mu(i, b)  (coeff: one weight per dimension).
template <ActionSpace Space, class S>
void accumulate_kl_mean_grad(const HybridDistribution<Space, S>& old, const HybridDistribution<Space, S>& cur,
                             const VectorXT<S>& coeff, DistributionGrad<Space, S>& grad) {
  const Index dc = cur.shape().continuous();
  for (Index b = 0; b < cur.states(); ++b)
    for (Index i = 0; i < dc; ++i)
      grad.mean(i, b) += coeff(i) * (cur.mean(i, b) - old.mean(i, b)) / (old.std(i, b) * old.std(i, b));
}

/// grad.std(i, b) += coeff(i) * d KL_sigma(i, b) / d sigma(i, b) = coeff(i) * (1/sigma - sigma_old^2/sigma^3).
template <ActionSpace Space, class S>
void accumulate_kl_std_grad(const HybridDistribution<Space, S>& old, const HybridDistribution<Space, S>& cur,
                            const VectorXT<S>& coeff, DistributionGrad<Space, S>& grad) {
  const Index dc = cur.shape().continuous();
  for (Index b = 0; b < cur.states(); ++b)
    for (Index i = 0; i < dc; ++i) {
      const S s = cur.std(i, b), so = old.std(i, b);
      grad.std(i, b) += coeff(i) * (S(1) / s - so * so / (s * s * s));
    }
}

/// grad.logits(segment j, b) += coeff(j) * d KL(Cat_old,j || Cat_j) / d logits_j = coeff(j) * (p - p_old).
template <ActionSpace Space, class S>
void accumulate_kl_categorical_grad(const HybridDistribution<Space, S>& old, const HybridDistribution<Space, S>& cur,
                                    const VectorXT<S>& coeff, DistributionGrad<Space, S>& grad) {
  const auto& shape = cur.shape();
  for (Index b = 0; b < cur.states(); ++b)
    for (std::size_t j = 0; j < static_cast<std::size_t>(shape.discrete()); ++j) {
      const Index off = shape.offset(j);
      for (int q = 0; q < shape.choices(j); ++q)
        grad.logits(off + q, b) +=
            coeff(static_cast<Index>(j)) * (std::exp(cur.log_probs(off + q, b)) - std::exp(old.log_probs(off + q, b)));
    }
}

/// grad.std_raw = grad.std * d sigma / d std_raw = grad.std * sigmoid(std_raw).
template <ActionSpace Space, class S>
void chain_std_raw(const HybridDistribution<Space, S>& cur, DistributionGrad<Space, S>& grad) {
  const Index dc = cur.shape().continuous();
  for (Index b = 0; b < cur.states(); ++b)
    for (Index i = 0; i < dc; ++i) grad.std_raw(i, b) = grad.std(i, b) * gaussian::sigmoid(cur.std_raw(i, b));
}

}  // namespace hympo
