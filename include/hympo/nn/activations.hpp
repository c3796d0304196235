/// @file activations.hpp
/// Element-wise activations with backward passes written in terms of their outputs, so a
/// layer keeps one buffer (its output) for both passes.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "hympo/core/types.hpp"

namespace hympo::nn {

/// tanh: y = tanh(z); dz = dy * (1 - y^2).
struct Tanh {
  template <class M>
  static void forward(M& z) {
    z = z.array().tanh().matrix();
  }
  template <class Y, class D>
  static void backward(const Y& y, D& d) {
    d.array() *= (1 - y.array().square());
  }
};

/// ELU (alpha 1): y = z for z > 0, e^z - 1 otherwise; dz = dy * (y > 0 ? 1 : y + 1).
/// Written as max(z, 0) + exp(min(z, 0)) - 1 and dy * (min(y, 0) + 1): Eigen 3.4 evaluates
/// select() one scalar at a time (and calls scalar expm1f), which made ELU 30-40% of the policy
/// network's forward+backward; min/max/exp are all SIMD packets. exp(v) - 1 near 0 has an
/// absolute error of one ulp of 1, far below float noise in a hidden activation.
struct Elu {
  template <class M>
  static void forward(M& z) {
    using S = typename M::Scalar;
    z = (z.array().max(S(0)) + z.array().min(S(0)).exp() - S(1)).matrix();
  }
  template <class Y, class D>
  static void backward(const Y& y, D& d) {
    using S = typename Y::Scalar;
    d.array() *= y.array().min(S(0)) + S(1);
  }

  /// y = ELU(y + b) for one column of n entries: a SIMD packet at a time through fixed-size
  /// expressions and a zero-padded last packet, so every entry takes the same path wherever the
  /// column sits in memory. Lets a layer add its bias in the activation pass.
  template <class S>
  static void forward_bias(S* y, const S* b, Index n) {
    constexpr Index w = Eigen::internal::packet_traits<S>::size;
    using A = Eigen::Array<S, w, 1>;
    auto apply = [](S* yp, const S* bp) {
      Eigen::Map<A> yv(yp);
      const A z = yv + Eigen::Map<const A>(bp);
      yv = z.max(S(0)) + z.min(S(0)).exp() - S(1);
    };
    const Index full = (n / w) * w;
    for (Index i = 0; i < full; i += w) apply(y + i, b + i);
    if (full < n) {
      S ty[w] = {}, tb[w] = {};
      std::copy(y + full, y + n, ty);
      std::copy(b + full, b + n, tb);
      apply(ty, tb);
      std::copy(ty, ty + (n - full), y + full);
    }
  }
};

}  // namespace hympo::nn
