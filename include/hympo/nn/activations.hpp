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
};

}  // namespace hympo::nn
