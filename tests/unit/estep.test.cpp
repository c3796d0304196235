// SPDX-License-Identifier: Apache-2.0
// E-step: weights, the temperature dual and its derivative against independent math; the
// temperature found by Adam on the dual matches a golden-section minimisation of g(eta), and
// the realised KL(q || pi_old) at that temperature is close to epsilon.
#include <catch2/catch.hpp>

#include <hympo/core/rng.hpp>
#include <hympo/mpo/duals.hpp>
#include <hympo/mpo/estep.hpp>
#include <hympo/nn/adam.hpp>

#include <cmath>
#include "tolerance.hpp"

using namespace hympo;
using Row = RowVectorXT<double>;

namespace {
// g(eta) written directly from its definition (no max-shift: values are small here).
double dual(const Row& q, Index states, int n, double eta, double eps) {
  double s = 0;
  for (Index i = 0; i < states; ++i) {
    double z = 0;
    for (int k = 0; k < n; ++k) z += std::exp(q(i * n + k) / eta);
    s += std::log(z / n);
  }
  return eta * eps + eta * s / static_cast<double>(states);
}
Row q_table(Index states, int n, std::uint64_t seed) {
  Rng rng(seed);
  Row q(states * n);
  for (Index c = 0; c < q.size(); ++c) q(c) = rng.normal() * (1.0 + static_cast<double>(c / n % 3));
  return q;
}
}  // namespace

TEST_CASE("E-step weights are a per-state softmax of Q/eta and the dual matches its definition", "[estep]") {
  const Index states = 5;
  const int n = 8;
  const Row q = q_table(states, n, 1);
  Row w;
  const auto r = mpo::estep(q, states, n, 0.7, 0.1, w);
  for (Index s = 0; s < states; ++s) {
    double z = 0;
    for (int k = 0; k < n; ++k) z += std::exp(q(s * n + k) / 0.7);
    for (int k = 0; k < n; ++k) CHECK_THAT(w(s * n + k), tol::near(std::exp(q(s * n + k) / 0.7) / z, 1e-12));
  }
  CHECK_THAT(r.dual, tol::near(dual(q, states, n, 0.7, 0.1), 1e-12));
  const double h = 1e-6;
  const double fd = (dual(q, states, n, 0.7 + h, 0.1) - dual(q, states, n, 0.7 - h, 0.1)) / (2 * h);
  CHECK_THAT(r.dual_grad, tol::near(fd, 1e-6));
}

TEST_CASE("Adam on the temperature dual finds the minimiser of g and KL(q||pi) ~ epsilon", "[estep]") {
  const Index states = 64;
  const int n = 20;
  const double eps = 0.1;
  const Row q = q_table(states, n, 7);
  // Independent 1-D search: g is convex in eta; golden section on log(eta).
  double lo = std::log(1e-3), hi = std::log(1e3);
  const double phi = (std::sqrt(5.0) - 1) / 2;
  for (int i = 0; i < 200; ++i) {
    const double a = hi - phi * (hi - lo), b = lo + phi * (hi - lo);
    if (dual(q, states, n, std::exp(a), eps) < dual(q, states, n, std::exp(b), eps))
      hi = b;
    else
      lo = a;
  }
  const double eta_star = std::exp(0.5 * (lo + hi));
  // hympo's parameterisation and optimiser: softplus(raw) + 1e-8, Adam 1e-2, many steps.
  VectorXT<double> raw(1), grad(1);
  raw(0) = mpo::dual_raw(1.0);
  nn::Adam<double> adam(1, {1e-2});
  Row w;
  for (int i = 0; i < 6000; ++i) {
    const double eta = mpo::dual_value(raw(0));
    const auto r = mpo::estep(q, states, n, eta, eps, w);
    grad(0) = r.dual_grad * mpo::dual_slope(raw(0));
    adam.step(raw, grad);
    mpo::clamp_duals(raw, -18.0);
  }
  const double eta = mpo::dual_value(raw(0));
  CHECK_THAT(eta, tol::near(eta_star, 0.02));
  const auto r = mpo::estep(q, states, n, eta, eps, w);
  // At the optimum of the dual the KL of the sample-based q equals epsilon (stationarity).
  CHECK_THAT(r.kl_q, tol::near(eps, 0.10));
}

TEST_CASE("Duals: softplus parameterisation, slope and clamp", "[estep][duals]") {
  CHECK_THAT(mpo::dual_value(mpo::dual_raw(2.5)), tol::near(2.5, 1e-12));
  const double h = 1e-6, x = 0.3;
  CHECK_THAT(mpo::dual_slope(x), tol::near((mpo::dual_value(x + h) - mpo::dual_value(x - h)) / (2 * h), 1e-7));
  VectorXT<double> raw(2);
  raw << -30.0, 1.0;
  mpo::clamp_duals(raw, -18.0);
  CHECK(raw(0) == -18.0);
  CHECK(raw(1) == 1.0);
  CHECK(mpo::dual_value(-18.0) > 0);
}

TEST_CASE("E-step with a prior: weights p exp(Q/eta) normalised, the dual and its derivative by definition",
          "[estep][exact]") {
  const Index states = 4;
  const int n = 6;
  const Row q = q_table(states, n, 7);
  Rng rng(8);
  Row lp(states * n);
  for (Index s = 0; s < states; ++s) {  // a random distribution per state
    double z = 0;
    for (int k = 0; k < n; ++k) z += (lp(s * n + k) = rng.uniform(0.1, 1.0));
    for (int k = 0; k < n; ++k) lp(s * n + k) = std::log(lp(s * n + k) / z);
  }
  auto g = [&](double eta) {
    double sum = 0;
    for (Index s = 0; s < states; ++s) {
      double z = 0;
      for (int k = 0; k < n; ++k) z += std::exp(lp(s * n + k)) * std::exp(q(s * n + k) / eta);
      sum += std::log(z);
    }
    return eta * 0.1 + eta * sum / static_cast<double>(states);
  };
  const double eta = 0.8;
  Row w;
  const auto r = mpo::estep_with_prior(q, lp.data(), states, n, eta, 0.1, w);
  double kl = 0;
  for (Index s = 0; s < states; ++s) {
    double z = 0;
    for (int k = 0; k < n; ++k) z += std::exp(lp(s * n + k) + q(s * n + k) / eta);
    for (int k = 0; k < n; ++k) {
      const double want = std::exp(lp(s * n + k) + q(s * n + k) / eta) / z;
      CHECK_THAT(w(s * n + k), tol::near(want, 1e-12, 1e-15));
      kl += want * (std::log(want) - lp(s * n + k)) / static_cast<double>(states);
    }
  }
  CHECK_THAT(r.dual, tol::near(g(eta), 1e-12));
  const double h = 1e-5;
  CHECK_THAT(r.dual_grad, tol::near((g(eta + h) - g(eta - h)) / (2 * h), 1e-7));
  CHECK_THAT(r.kl_q, tol::near(kl, 1e-10, 1e-14));
  // A uniform prior is the sample-based E-step.
  Row uniform = Row::Constant(states * n, -std::log(static_cast<double>(n))), w2;
  const auto a = mpo::estep_with_prior(q, uniform.data(), states, n, eta, 0.1, w);
  const auto b = mpo::estep(q, states, n, eta, 0.1, w2);
  CHECK_THAT(a.dual, tol::near(b.dual, 1e-12));
  CHECK_THAT(a.dual_grad, tol::near(b.dual_grad, 1e-10, 1e-12));
  CHECK_THAT(a.kl_q, tol::near(b.kl_q, 1e-10, 1e-12));
  for (Index c = 0; c < w.size(); ++c) CHECK_THAT(w(c), tol::near(w2(c), 1e-12, 1e-15));
}

TEST_CASE("E-step in float: the dual's derivative stays exact for large Q and a small temperature", "[estep]") {
  // Q near 1e5 and eta = 0.05: Q / eta is 2e6, where a float's spacing is 0.25. The derivative
  // was the difference of two such terms (mean lse and mean sum_k w Q / eta), each rounded in
  // float: about 0.1 off, against a KL of order 1. Now it is formed from shifted terms.
  const Index states = 8;
  const int n = 20;
  const float eta = 0.05f, eps = 0.1f;
  Rng rng(31);
  RowVectorXT<float> q(states * n);
  for (Index c = 0; c < q.size(); ++c) q(c) = 1e5f + static_cast<float>(rng.normal()) * 0.2f;
  RowVectorXT<float> w;
  const auto r = mpo::estep(q, states, n, eta, eps, w);
  // The reference in long double, from the same float values.
  long double kl = 0;
  for (Index s = 0; s < states; ++s) {
    long double mx = q(s * n);
    for (int k = 1; k < n; ++k) mx = std::max<long double>(mx, q(s * n + k));
    long double z = 0;
    for (int k = 0; k < n; ++k) z += std::exp((static_cast<long double>(q(s * n + k)) - mx) / eta);
    for (int k = 0; k < n; ++k) {
      const long double wk = std::exp((static_cast<long double>(q(s * n + k)) - mx) / eta) / z;
      if (wk > 0) kl += wk * std::log(n * wk) / states;
    }
  }
  const double want_grad = static_cast<double>(eps) - static_cast<double>(kl);
  INFO("KL " << static_cast<double>(kl) << ", dual derivative " << r.dual_grad << ", want " << want_grad);
  CHECK(std::abs(r.kl_q - static_cast<double>(kl)) < 1e-4);
  CHECK(std::abs(r.dual_grad - want_grad) < 1e-4);
  // And with a prior (the exact E-step's path): a uniform one gives the same.
  RowVectorXT<float> lp = RowVectorXT<float>::Constant(states * n, -std::log(static_cast<float>(n))), w2;
  const auto r2 = mpo::estep_with_prior(q, lp.data(), states, n, eta, eps, w2);
  CHECK(std::abs(r2.dual_grad - want_grad) < 1e-4);
  CHECK(std::abs(r2.kl_q - static_cast<double>(kl)) < 1e-4);
}
