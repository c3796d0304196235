/// @file layer_norm.hpp
/// `LayerNorm`: per column, y = gain * (x - mean) / sqrt(var + eps) + bias over the features.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <cmath>

#include "hympo/core/error.hpp"
#include "hympo/core/types.hpp"
#include "hympo/nn/parameters.hpp"

namespace hympo::nn {

template <class S>
class LayerNorm {
 public:
  LayerNorm() = default;
  LayerNorm(ParamLayout& layout, Index features, S eps = S(1e-5))
      : n_(features), g_off_(layout.reserve(features)), b_off_(layout.reserve(features)), eps_(eps) {}

  Index features() const { return n_; }

  void init(Parameters<S>& p) const {
    p.value.segment(g_off_, n_).setOnes();
    p.value.segment(b_off_, n_).setZero();
  }

  /// Normalises `x` in place into x_hat (kept by the caller for backward), records 1/std per
  /// column in inv_std, then writes y = gain * x_hat + bias into `y` (may alias nothing).
  template <class X, class Y>
  void forward(const Parameters<S>& p, X& x_hat, RowVectorXT<S>& inv_std, Y& y) const {
    hympo::detail::check_dim("LayerNorm::forward", "input (rows)", x_hat.rows(), n_);
    inv_std.resize(x_hat.cols());
    for (Index c = 0; c < x_hat.cols(); ++c) {
      auto xc = x_hat.col(c);
      auto yc = y.col(c);
      inv_std(c) = forward_column(p, xc, yc);
    }
  }

  /// One column of forward(): normalises x in place, writes y (tanh(y) when `Tanh`), returns
  /// 1/std. Lets a caller fuse building the input, the normalisation and the activation into
  /// one pass per column while the column is in cache. Mean and variance come from one read
  /// of the column (sum and sum of squares, shifted by the first entry against cancellation).
  /// With KeepXhat = false the column is left unchanged (inference: no backward will follow).
  template <bool Tanh = false, bool KeepXhat = true, class XC, class YC>
  S forward_column(const Parameters<S>& p, XC& col, YC& y) const {
    const auto g = p.value.segment(g_off_, n_);
    const auto b = p.value.segment(b_off_, n_);
    // Shifted by the first entry (exact for the variance, and no cancellation when the mean is
    // far from zero compared with the spread); sum and sum of squares in one SIMD read.
    const S k = col(0);
    S sum = 0, sq = 0;
    shifted_sums(col.data(), n_, k, sum, sq);
    const S inv_n = S(1) / static_cast<S>(n_);
    const S shifted_mean = sum * inv_n;
    const S var = std::max(sq * inv_n - shifted_mean * shifted_mean, S(0));
    const S is = S(1) / std::sqrt(var + eps_);
    const S m = k + shifted_mean;
    if constexpr (KeepXhat) {
      col = ((col.array() - m) * is).matrix();
      if constexpr (Tanh) y = (g.array() * col.array() + b.array()).tanh().matrix();
      else y = (g.array() * col.array() + b.array()).matrix();
    } else {
      if constexpr (Tanh) y = (g.array() * ((col.array() - m) * is) + b.array()).tanh().matrix();
      else y = (g.array() * ((col.array() - m) * is) + b.array()).matrix();
    }
    return is;
  }

  /// Given dL/dy in `d` (overwritten with dL/dx) and the forward's x_hat and inv_std, adds
  /// dL/dgain and dL/dbias to p.grad.
  template <class XH, class D>
  void backward(Parameters<S>& p, const XH& x_hat, const RowVectorXT<S>& inv_std, D& d) const {
    const auto g = p.value.segment(g_off_, n_);
    auto dg = p.grad.segment(g_off_, n_);
    auto db = p.grad.segment(b_off_, n_);
    const S inv_n = S(1) / static_cast<S>(n_);
    for (Index c = 0; c < d.cols(); ++c) {
      auto dc = d.col(c);
      const auto xh = x_hat.col(c);
      dg += dc.cwiseProduct(xh);
      db += dc;
      dc = dc.cwiseProduct(g);  // dL/dx_hat
      const S m1 = dc.sum() * inv_n;
      const S m2 = dc.dot(xh) * inv_n;
      dc = inv_std(c) * (dc.array() - m1 - xh.array() * m2).matrix();
    }
  }

 private:
  static void shifted_sums(const S* x, Index n, S k, S& sum, S& sq) {
    using P = typename Eigen::internal::packet_traits<S>::type;
    constexpr Index w = Eigen::internal::packet_traits<S>::size;
    Index i = 0;
    if constexpr (w > 1) {
      const P pk = Eigen::internal::pset1<P>(k);
      P ps = Eigen::internal::pset1<P>(S(0)), pq = ps;
      for (; i + w <= n; i += w) {
        const P v = Eigen::internal::psub(Eigen::internal::ploadu<P>(x + i), pk);
        ps = Eigen::internal::padd(ps, v);
        pq = Eigen::internal::padd(pq, Eigen::internal::pmul(v, v));
      }
      sum = Eigen::internal::predux(ps);
      sq = Eigen::internal::predux(pq);
    }
    for (; i < n; ++i) {
      const S v = x[i] - k;
      sum += v;
      sq += v * v;
    }
  }

  Index n_ = 0, g_off_ = 0, b_off_ = 0;
  S eps_ = S(1e-5);
};

}  // namespace hympo::nn
