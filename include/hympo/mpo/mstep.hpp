/// @file mstep.hpp
/// The decoupled M-step of Hybrid MPO (docs/design.md section 3, step 3) on BT states with N sampled
/// actions each: the gradient of
///   - (1/BT) sum_s sum_k w_sk [log N(a_sk; mu_theta, sigma_old) + log N(a_sk; mu_old, sigma_theta)
///                              + sum_j log Cat(a_sk,j; logits_theta,j)]
///   + sg(alpha_mu) KL_mu + sg(alpha_sigma) KL_sigma + sg(alpha_d) KL_d
/// with respect to the policy's outputs (a DistributionGrad, for the network's backward pass),
/// and the multipliers' dual gradients alpha (eps - sg(KL)) through their softplus.
///
/// Dual layout (shared with the Learner): [eta, alpha_mean (k), alpha_std (k), alpha_discrete
/// (0/1)], k = Dc with per-dimension constraints, else 1 (0 without continuous dims).
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <limits>

#include "hympo/core/types.hpp"
#include "hympo/distributions/hybrid.hpp"
#include "hympo/mpo/config.hpp"
#include "hympo/mpo/duals.hpp"
#include "hympo/mpo/stats.hpp"
#include "hympo/spaces/action.hpp"

namespace hympo::mpo {

template <ActionSpace Space, class S = Scalar>
class MStep {
 public:
  /// `old`/`cur`: target and online policy at the BT states; `samples`: BT*N actions drawn
  /// from `old` (state-major); `weights`: the E-step's. Writes the policy-output gradient
  /// (grad()) and dual_grad(1..), and the KL and multiplier fields of `st`. `mask` (BT values,
  /// or nullptr: all real): states with mask 0 (padding) get no gradient and are left out of
  /// every mean; their E-step weights are 0. Allocates nothing once the batch shape is fixed.
  void compute(const HybridDistribution<Space, S>& old, const HybridDistribution<Space, S>& cur,
               const ActionBatch<Space, S>& samples, int n, const RowVectorXT<S>& weights, const VectorXT<S>& duals_raw,
               Index k, const MpoConfig& cfg, VectorXT<S>& dual_grad, UpdateStats& st,
               const RowVectorXT<S>* mask = nullptr) {
    const Index BT = cur.states();
    Index real = BT;
    if (mask)
      for (Index c = 0; c < BT; ++c) real -= (*mask)(c) == S(0) ? 1 : 0;
    auto drop_padding = [&](MatrixXT<S>& m) {
      if (mask && real < BT)
        for (Index c = 0; c < BT; ++c)
          if ((*mask)(c) == S(0)) m.col(c).setZero();
    };
    const Index Dc = cur.shape().continuous(), Dd = cur.shape().discrete();
    if constexpr (is_dynamic_space<Space>) {
      if (!(grad_.shape == cur.shape())) grad_.shape = cur.shape();
    }
    grad_.resize(BT);
    grad_.set_zero();
    const S inv_bt = S(1) / static_cast<S>(real);
    weighted_log_likelihood(old, cur, samples, n, weights, -inv_bt, grad_);
    if (Dc > 0) {
      kl_mean(old, cur, kl_m_);
      kl_std(old, cur, kl_s_);
      drop_padding(kl_m_);
      drop_padding(kl_s_);
      kl_m_dim_ = kl_m_.rowwise().sum() / static_cast<S>(real);
      kl_s_dim_ = kl_s_.rowwise().sum() / static_cast<S>(real);
      coeff_m_.resize(Dc);
      coeff_s_.resize(Dc);
      double worst_m = 0, worst_s = 0, am = 0, as = 0;
      for (Index i = 0; i < k; ++i) {
        const S rm = duals_raw(1 + i), rs = duals_raw(1 + k + i);
        const S a_m = dual_value(rm), a_s = dual_value(rs);
        am += static_cast<double>(a_m) / static_cast<double>(k);
        as += static_cast<double>(a_s) / static_cast<double>(k);
        const S klm = k == Dc ? kl_m_dim_(i) : kl_m_dim_.sum();
        const S kls = k == Dc ? kl_s_dim_(i) : kl_s_dim_.sum();
        worst_m = std::max(worst_m, static_cast<double>(klm));
        worst_s = std::max(worst_s, static_cast<double>(kls));
        if (k == Dc) {
          coeff_m_(i) = a_m * inv_bt;
          coeff_s_(i) = a_s * inv_bt;
        } else {
          coeff_m_.setConstant(a_m * inv_bt);
          coeff_s_.setConstant(a_s * inv_bt);
        }
        // alpha (eps - sg(KL)): d/d alpha = eps - KL.
        dual_grad(1 + i) = (static_cast<S>(cfg.epsilon_mean) - klm) * dual_slope(rm);
        dual_grad(1 + k + i) = (static_cast<S>(cfg.epsilon_std) - kls) * dual_slope(rs);
      }
      accumulate_kl_mean_grad(old, cur, coeff_m_, grad_);
      accumulate_kl_std_grad(old, cur, coeff_s_, grad_);
      st.kl_mean_rel = worst_m / cfg.epsilon_mean;
      st.kl_std_rel = worst_s / cfg.epsilon_std;
      st.alpha_mean = am;
      st.alpha_std = as;
      if (real == BT) {
        st.std_min = static_cast<double>(cur.std.minCoeff());
        st.std_max = static_cast<double>(cur.std.maxCoeff());
      } else {
        st.std_min = std::numeric_limits<double>::infinity();
        st.std_max = -st.std_min;
        for (Index c = 0; c < BT; ++c)
          if ((*mask)(c) != S(0)) {
            st.std_min = std::min(st.std_min, static_cast<double>(cur.std.col(c).minCoeff()));
            st.std_max = std::max(st.std_max, static_cast<double>(cur.std.col(c).maxCoeff()));
          }
      }
    }
    if (Dd > 0) {
      kl_categorical(old, cur, kl_d_);
      drop_padding(kl_d_);
      // mean over states and discrete dimensions: (1/Dd) sum_j, batch mean
      const S kld = kl_d_.sum() / static_cast<S>(kl_d_.rows() * real);
      const Index r = 1 + 2 * k;
      const S a_d = dual_value(duals_raw(r));
      coeff_d_.setConstant(Dd, a_d * inv_bt / static_cast<S>(Dd));
      accumulate_kl_categorical_grad(old, cur, coeff_d_, grad_);
      dual_grad(r) = (static_cast<S>(cfg.epsilon_discrete) - kld) * dual_slope(duals_raw(r));
      st.kl_discrete_rel = static_cast<double>(kld) / cfg.epsilon_discrete;
      st.alpha_discrete = static_cast<double>(a_d);
    }
    if (Dc > 0) chain_std_raw(cur, grad_);
    drop_padding(grad_.mean);
    drop_padding(grad_.std);
    drop_padding(grad_.std_raw);
    drop_padding(grad_.logits);
  }

  /// The loss gradient with respect to the policy network's raw outputs.
  const DistributionGrad<Space, S>& grad() const { return grad_; }

 private:
  MatrixXT<S> kl_m_, kl_s_, kl_d_;
  VectorXT<S> kl_m_dim_, kl_s_dim_, coeff_m_, coeff_s_, coeff_d_;
  DistributionGrad<Space, S> grad_;
};

}  // namespace hympo::mpo
