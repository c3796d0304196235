/// @file linear.hpp
/// `Linear`: y = W x + b on column-major batches (one sample per column), manual backward.
/// W (out x in) and b (out) live in a network's flat `Parameters`.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cmath>

#include "hympo/core/error.hpp"
#include "hympo/core/rng.hpp"
#include "hympo/core/types.hpp"
#include "hympo/nn/gemm.hpp"
#include "hympo/nn/parameters.hpp"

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
  void init(Parameters<S>& p, Rng& rng, double scale = 1.0) const {
    const double bound = scale / std::sqrt(static_cast<double>(in_));
    auto w = weight(p.value);
    for (Index j = 0; j < w.cols(); ++j)
      for (Index i = 0; i < w.rows(); ++i) w(i, j) = static_cast<S>(rng.uniform(-bound, bound));
    bias(p.value).setZero();
  }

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

  /// Given dL/dy (out x M) and the forward input x: adds dL/dW and dL/db to p.grad; when dx is
  /// non-null, writes dL/dx (in x M) into it.
  template <class X, class DY>
  void backward(Parameters<S>& p, const X& x, const DY& dy, MatrixXT<S>* dx, GemmWorkspace<S>& ws) const {
    auto dw = weight(p.grad);
    gemm(dw, dy, false, x, true, S(1), ws);
    auto db = bias(p.grad);
    for (Index c = 0; c < dy.cols(); ++c) db += dy.col(c);
    if (dx) {
      dx->resize(in_, dy.cols());
      dx->setZero();
      gemm(*dx, weight(p.value), true, dy, false, S(1), ws);
    }
  }

 private:
  Index in_ = 0, out_ = 0, w_off_ = 0, b_off_ = 0;
};

}  // namespace hympo::nn
