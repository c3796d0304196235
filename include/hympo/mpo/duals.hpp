/// @file duals.hpp
/// Dual variables (temperature and Lagrange multipliers) as softplus(raw) + 1e-8, with the raw
/// values clamped from below after each step (acme's parameterisation, see notes/mpo-reference.md).
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>

#include "hympo/core/types.hpp"
#include "hympo/distributions/gaussian.hpp"

namespace hympo::mpo {

inline constexpr double dual_floor = 1e-8;

template <class S>
S dual_value(S raw) {
  return gaussian::softplus(raw) + static_cast<S>(dual_floor);
}
/// d value / d raw.
template <class S>
S dual_slope(S raw) {
  return gaussian::sigmoid(raw);
}
/// The raw value that gives `value` (value > 1e-8).
inline double dual_raw(double value) { return gaussian::softplus_inverse(value - dual_floor); }

template <class V>
void clamp_duals(V& raw, double raw_min) {
  using S = typename V::Scalar;
  raw = raw.cwiseMax(static_cast<S>(raw_min));
}

}  // namespace hympo::mpo
