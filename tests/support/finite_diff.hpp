// SPDX-License-Identifier: Apache-2.0
// Central finite differences and the relative-error measure used by every gradient test.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <functional>

namespace hympo::test {

/// Central-difference gradient of f at x (step h), written into g (same size as x).
/// x is perturbed in place and restored.
template <class Vec>
Vec numeric_gradient(const std::function<double()>& f, Vec& x, double h = 1e-6) {
  Vec g(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const auto saved = x(i);
    x(i) = saved + h;
    const double fp = f();
    x(i) = saved - h;
    const double fm = f();
    x(i) = saved;
    g(i) = static_cast<typename Vec::Scalar>((fp - fm) / (2 * h));
  }
  return g;
}

/// ||a - b|| / max(||a||, ||b||, floor): the relative error of two gradients as vectors.
template <class A, class B>
double relative_error(const A& a, const B& b, double floor = 1e-12) {
  const double num = (a.template cast<double>() - b.template cast<double>()).norm();
  const double den = std::max({a.template cast<double>().norm(), b.template cast<double>().norm(), floor});
  return num / den;
}

}  // namespace hympo::test
