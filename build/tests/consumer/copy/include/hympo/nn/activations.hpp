/// @file activations.hpp
/// Element-wise activations with backward passes written in terms of their outputs, so a
/// layer keeps one buffer (its output) for both passes.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cmath>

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
struct Elu {
  template <class M>
  static void forward(M& z) {
    using S = typename M::Scalar;
    z = z.unaryExpr([](S v) { return v > S(0) ? v : std::expm1(v); });
  }
  template <class Y, class D>
  static void backward(const Y& y, D& d) {
    using S = typename Y::Scalar;
    d.array() *= (y.array() > S(0)).select(S(1), y.array() + S(1));
  }
};

}  // namespace hympo::nn
