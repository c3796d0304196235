/// @file layer_norm.hpp
/// `LayerNorm`: per column, y = gain * (x - mean) / sqrt(var + eps) + bias over the features.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "hympo/core/error.hpp"
#include "hympo/core/linkage.hpp"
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
    hympo::detail::check_dim("LayerNorm::forward", "output (rows)", y.rows(), n_);
    inv_std.resize(x_hat.cols());
    for (Index c0 = 0; c0 < x_hat.cols(); c0 += block_columns) {
      const Index nc = std::min(block_columns, x_hat.cols() - c0);
      forward_block<false, true>(p, &x_hat.coeffRef(0, c0), x_hat.outerStride(), &y.coeffRef(0, c0), y.outerStride(),
                                 nc, inv_std.data() + c0);
    }
  }

  /// Columns handled together by forward_block(): one SIMD packet of them, so that their means
  /// and inverse standard deviations are computed in one packet (a transposition replaces one
  /// horizontal reduction, square root and division per column).
  static constexpr Index block_columns = Eigen::internal::packet_traits<S>::size;

  /// nc <= block_columns columns of forward(): x (leading dimension ldx) is normalised in place
  /// when KeepXhat (training: backward needs x_hat) and left unchanged otherwise; y (leading
  /// dimension ldy) gets gain * x_hat + bias, through tanh when `Tanh`; inv_std (when not null)
  /// gets 1/std per column. Mean and variance come from one read of each column (sum and sum of
  /// squares, shifted by the column's first entry: exact for the variance and no cancellation
  /// when the mean is far from zero compared with the spread). Lets a caller fuse building the
  /// input, the normalisation and the activation into one pass while the columns are in cache.
  template <bool Tanh, bool KeepXhat>
  void forward_block(const Parameters<S>& p, S* x, Index ldx, S* y, Index ldy, Index nc, S* inv_std) const;

  /// Given dL/dy in `d` (overwritten with dL/dx) and the forward's x_hat and inv_std, adds
  /// dL/dgain and dL/dbias to p.grad.
  template <class XH, class D>
  void backward(Parameters<S>& p, const XH& x_hat, const RowVectorXT<S>& inv_std, D& d) const {
    auto dg = p.grad.segment(g_off_, n_);
    auto db = p.grad.segment(b_off_, n_);
    backward_columns(p, x_hat, inv_std, d, 0, d.cols(), dg.data(), db.data());
  }

  /// backward() for columns c0 .. c0+nc-1 only, adding their dL/dgain and dL/dbias to dg and db
  /// (n entries each) instead of p.grad: column blocks can run in parallel, each with its own
  /// partial sums, added in block order afterwards.
  template <class XH, class D>
  void backward_columns(const Parameters<S>& p, const XH& x_hat, const RowVectorXT<S>& inv_std, D& d, Index c0,
                        Index nc, S* dg_out, S* db_out) const {
    const auto g = p.value.segment(g_off_, n_);
    Eigen::Map<VectorXT<S>> dg(dg_out, n_), db(db_out, n_);
    const S inv_n = S(1) / static_cast<S>(n_);
    for (Index c = c0; c < c0 + nc; ++c) {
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

  Index gain_offset() const { return g_off_; }
  Index bias_offset() const { return b_off_; }

 private:
  // Per column j < nc: mean[j] and is[j] = 1 / sqrt(var + eps). A block keeps each
  // column's partial sums as packets and transposes them, so lane j of one packet holds column
  // j's totals and the rest is one packet of arithmetic for all columns.
  void column_statistics(const S* x, Index ldx, Index nc, S* mean, S* is) const {
    using namespace Eigen::internal;
    using P = typename packet_traits<S>::type;
    constexpr Index w = packet_traits<S>::size;
    const S inv_n = S(1) / static_cast<S>(n_);
    const Index full = (n_ / w) * w;
    if constexpr (w > 1) {
      if (full > 0) {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wignored-attributes"  // vector-type attributes on PacketBlock's argument
        PacketBlock<P, w> ps, pq;
#pragma GCC diagnostic pop
        S ks[w], rs[w], rq[w];
        for (Index j = 0; j < w; ++j) {
          // A partial block repeats its last column, so every column goes through the same
          // arithmetic wherever it sits in a batch.
          const S* xj = x + std::min(j, nc - 1) * ldx;
          ks[j] = xj[0];
          const P pk = pset1<P>(ks[j]);
          P s = pset1<P>(S(0)), q = s;
          for (Index i = 0; i < full; i += w) {
            const P v = psub(ploadu<P>(xj + i), pk);
            s = padd(s, v);
            q = pmadd(v, v, q);
          }
          ps.packet[j] = s;
          pq.packet[j] = q;
          S ts = 0, tq = 0;
          for (Index i = full; i < n_; ++i) {
            const S v = xj[i] - ks[j];
            ts += v;
            tq += v * v;
          }
          rs[j] = ts;
          rq[j] = tq;
        }
        ptranspose(ps);
        ptranspose(pq);
        P s = ploadu<P>(rs), q = ploadu<P>(rq);
        for (Index j = 0; j < w; ++j) {
          s = padd(s, ps.packet[j]);
          q = padd(q, pq.packet[j]);
        }
        const P pn = pset1<P>(inv_n);
        const P sm = pmul(s, pn);
        const P var = pmax(psub(pmul(q, pn), pmul(sm, sm)), pset1<P>(S(0)));
        S is_all[w], mean_all[w];
        pstoreu(is_all, pdiv(pset1<P>(S(1)), psqrt(padd(var, pset1<P>(eps_)))));
        pstoreu(mean_all, padd(ploadu<P>(ks), sm));
        std::copy(is_all, is_all + nc, is);
        std::copy(mean_all, mean_all + nc, mean);
        return;
      }
    }
    for (Index j = 0; j < nc; ++j) {
      const S* xj = x + j * ldx;
      const S k = xj[0];
      S s = 0, q = 0;
      for (Index i = 0; i < n_; ++i) {
        const S v = xj[i] - k;
        s += v;
        q += v * v;
      }
      const S sm = s * inv_n;
      const S var = std::max(q * inv_n - sm * sm, S(0));
      is[j] = S(1) / std::sqrt(var + eps_);
      mean[j] = k + sm;
    }
  }

  Index n_ = 0, g_off_ = 0, b_off_ = 0;
  S eps_ = S(1e-5);
};

// Defined outside the class, so that HYMPO_COMPILED_KERNELS can declare its instantiations
// extern (an in-class definition is inline and would be instantiated in every file again).
template <class S>
template <bool Tanh, bool KeepXhat>
void LayerNorm<S>::forward_block(const Parameters<S>& p, S* x, Index ldx, S* y, Index ldy, Index nc, S* inv_std) const {
  eigen_assert(nc >= 1 && nc <= block_columns);
  S mean[block_columns], is[block_columns];
  column_statistics(x, ldx, nc, mean, is);
  // A packet of features at a time through fixed-size expressions, the last partial packet
  // through a zero-padded copy: every entry takes the same (SIMD) path wherever its column
  // sits in memory, so Q(s, a) does not depend on the batch it is computed in.
  constexpr Index w = block_columns;
  using A = Eigen::Array<S, w, 1>;
  const S* gp = p.value.data() + g_off_;
  const S* bp = p.value.data() + b_off_;
  const Index full = (n_ / w) * w;
  for (Index j = 0; j < nc; ++j) {
    S* xj = x + j * ldx;
    S* yj = y + j * ldy;
    const S m = mean[j], s = is[j];
    auto apply = [m, s](const S* xin, const S* gin, const S* bin, [[maybe_unused]] S* xout, S* yout) {
      const Eigen::Map<const A> xv(xin), gv(gin), bv(bin);
      const A xh = (xv - m) * s;
      if constexpr (KeepXhat) Eigen::Map<A>{xout} = xh;
      Eigen::Map<A> yv(yout);
      if constexpr (Tanh)
        yv = (gv * xh + bv).tanh();
      else
        yv = gv * xh + bv;
    };
    for (Index i = 0; i < full; i += w) apply(xj + i, gp + i, bp + i, xj + i, yj + i);
    if (full < n_) {
      const Index r = n_ - full;
      S tx[w] = {}, tg[w] = {}, tb[w] = {}, ty[w];
      std::copy(xj + full, xj + n_, tx);
      std::copy(gp + full, gp + n_, tg);
      std::copy(bp + full, bp + n_, tb);
      apply(tx, tg, tb, tx, ty);
      if constexpr (KeepXhat) std::copy(tx, tx + r, xj + full);
      std::copy(ty, ty + r, yj + full);
    }
    if (inv_std) inv_std[j] = s;
  }
}

#if HYMPO_INSTANTIATIONS
// Compiled once, in the kernels library (core/linkage.hpp, src/hympo_kernels.cpp).
HYMPO_INSTANTIATION template class LayerNorm<float>;
HYMPO_INSTANTIATION template void LayerNorm<float>::forward_block<true, true>(const Parameters<float>&, float*, Index,
                                                                              float*, Index, Index, float*) const;
HYMPO_INSTANTIATION template void LayerNorm<float>::forward_block<true, false>(const Parameters<float>&, float*, Index,
                                                                               float*, Index, Index, float*) const;
#endif

}  // namespace hympo::nn
