/// @file linear.hpp
/// `Linear`: y = W x + b on column-major batches (one sample per column), manual backward.
/// W (out x in) and b (out) live in a network's flat `Parameters`.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cmath>

#include "hympo/core/error.hpp"
#include "hympo/core/linkage.hpp"
#include "hympo/core/rng.hpp"
#include "hympo/core/types.hpp"
#include "hympo/nn/gemm.hpp"
#include "hympo/nn/parameters.hpp"
#include "hympo/nn/thread_pool.hpp"

namespace hympo::nn {

template <class S>
class Linear {
 public:
  using WeightMap = Eigen::Map<MatrixXT<S>>;
  using ConstWeightMap = Eigen::Map<const MatrixXT<S>>;
  using BiasMap = Eigen::Map<VectorXT<S>>;
  using ConstBiasMap = Eigen::Map<const VectorXT<S>>;

  Linear() = default;
  Linear(ParamLayout& layout, Index in, Index out)
      : in_(in), out_(out), w_off_(layout.reserve(in * out)), b_off_(layout.reserve(out)) {}

  Index in() const { return in_; }
  Index out() const { return out_; }

  ConstWeightMap weight(const VectorXT<S>& flat) const { return {flat.data() + w_off_, out_, in_}; }
  WeightMap weight(VectorXT<S>& flat) const { return {flat.data() + w_off_, out_, in_}; }
  ConstBiasMap bias(const VectorXT<S>& flat) const { return {flat.data() + b_off_, out_}; }
  BiasMap bias(VectorXT<S>& flat) const { return {flat.data() + b_off_, out_}; }

  /// W ~ U(-scale/sqrt(in), scale/sqrt(in)) (scale 1: the usual fan-in rule), b = 0.
  void init(Parameters<S>& p, Rng& rng, double scale = 1.0) const;

  /// y = W x + b; y is resized to out x M (no allocation when the size is unchanged).
  template <class X>
  void forward(const Parameters<S>& p, const X& x, MatrixXT<S>& y, GemmWorkspace<S>& ws) const {
    hympo::detail::check_dim("Linear::forward", "input (rows)", x.rows(), in_);
    y.resize(out_, x.cols());
    forward_into(p, x, y, ws);
  }

  /// y = W x + b into an existing out x M block (e.g. some columns of a larger buffer).
  template <class X, class Y>
  void forward_into(const Parameters<S>& p, const X& x, Y&& y, GemmWorkspace<S>& ws) const {
    eigen_assert(y.rows() == out_ && y.cols() == x.cols());
    const auto b = bias(p.value);
    for (Index c = 0; c < y.cols(); ++c) y.col(c) = b;
    gemm(y, weight(p.value), false, x, false, S(1), ws);
  }

  /// forward_into() in column blocks of column_block columns, on `pool` (or in order without
  /// one); ws holds one workspace per worker.
  template <class X, class Y>
  void forward_into(const Parameters<S>& p, const X& x, Y&& y, ThreadPool* pool, GemmWorkspace<S>* ws) const {
    const Blocks cols{x.cols(), column_block};
    parallel_for(pool, cols.count(), [&](Index t, int w) {
      forward_into(p, x.middleCols(cols.begin(t), cols.size(t)), y.middleCols(cols.begin(t), cols.size(t)), ws[w]);
    });
  }

  /// Given dL/dy (out x M) and the forward input x: adds dL/dW and dL/db to p.grad; when dx is
  /// non-null, writes dL/dx (in x M) into it.
  template <class X, class DY>
  void backward(Parameters<S>& p, const X& x, const DY& dy, MatrixXT<S>* dx, GemmWorkspace<S>& ws) const {
    backward(p, x, dy, dx, nullptr, &ws);
  }

  /// backward() split into tasks that depend only on the shapes: row blocks of dW and db
  /// (row_blocks(out)), and column blocks of dx (column_block columns each). On `pool` (or in
  /// order without one); ws holds one workspace per worker.
  template <class X, class DY>
  void backward(Parameters<S>& p, const X& x, const DY& dy, MatrixXT<S>* dx, ThreadPool* pool,
                GemmWorkspace<S>* ws) const;

  /// Columns per task of dx in the parallel backward.
  static constexpr Index column_block = 256;

 private:
  Index in_ = 0, out_ = 0, w_off_ = 0, b_off_ = 0;
};

// Defined outside the class, so that HYMPO_COMPILED_KERNELS can declare these instantiations
// extern (in-class definitions are inline and would be instantiated in every file again).
template <class S>
void Linear<S>::init(Parameters<S>& p, Rng& rng, double scale) const {
  const double bound = scale / std::sqrt(static_cast<double>(in_));
  auto w = weight(p.value);
  for (Index j = 0; j < w.cols(); ++j)
    for (Index i = 0; i < w.rows(); ++i) w(i, j) = static_cast<S>(rng.uniform(-bound, bound));
  bias(p.value).setZero();
}

template <class S>
template <class X, class DY>
void Linear<S>::backward(Parameters<S>& p, const X& x, const DY& dy, MatrixXT<S>* dx, ThreadPool* pool,
                         GemmWorkspace<S>* ws) const {
  auto dw = weight(p.grad);
  auto db = bias(p.grad);
  const Blocks rows = row_blocks(out_);
  const Blocks cols{dx ? dy.cols() : 0, column_block};
  if (dx) dx->resize(in_, dy.cols());
  const auto w = weight(p.value);
  parallel_for(pool, rows.count() + cols.count(), [&](Index t, int worker) {
    if (t < rows.count()) {
      const Index r0 = rows.begin(t), nr = rows.size(t);
      auto dwr = dw.middleRows(r0, nr);
      gemm(dwr, dy.middleRows(r0, nr), false, x, true, S(1), ws[worker]);
      auto dbr = db.segment(r0, nr);
      for (Index c = 0; c < dy.cols(); ++c) dbr += dy.col(c).segment(r0, nr);
    } else {
      const Index c0 = cols.begin(t - rows.count()), nc = cols.size(t - rows.count());
      auto dxc = dx->middleCols(c0, nc);
      dxc.setZero();
      gemm(dxc, w, true, dy.middleCols(c0, nc), false, S(1), ws[worker]);
    }
  });
}

#if HYMPO_INSTANTIATIONS
// Compiled once, in the kernels library (core/linkage.hpp, src/hympo_kernels.cpp): the class and the backward
// passes of the networks' inputs (a batch, or a block of columns of one).
HYMPO_INSTANTIATION template class Linear<float>;
HYMPO_INSTANTIATION template void Linear<float>::backward<MatrixXT<float>, MatrixXT<float>>(
    Parameters<float>&, const MatrixXT<float>&, const MatrixXT<float>&, MatrixXT<float>*, ThreadPool*,
    GemmWorkspace<float>*) const;
HYMPO_INSTANTIATION template void
Linear<float>::backward<Eigen::Block<const MatrixXT<float>, -1, -1, true>, MatrixXT<float>>(
    Parameters<float>&, const Eigen::Block<const MatrixXT<float>, -1, -1, true>&, const MatrixXT<float>&,
    MatrixXT<float>*, ThreadPool*, GemmWorkspace<float>*) const;
#endif

}  // namespace hympo::nn
