// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <hympo/distributions/categorical.hpp>

#include <array>
#include <cmath>
#include "tolerance.hpp"

using namespace hympo;
using Mat = MatrixXT<double>;
using Row = RowVectorXT<double>;
using IMat = Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic>;

namespace {
constexpr std::array<int, 2> choices{3, 2};
constexpr std::array<int, 2> offsets{0, 3};
}  // namespace

TEST_CASE("log_softmax normalises each segment, also for huge logits", "[categorical]") {
  Mat logits(5, 2), lp;
  logits << 1, 1000, 2, 1000, 3, -1000, 0, 50, 0, -50;
  categorical::log_softmax(logits, choices, offsets, lp);
  for (Index b = 0; b < 2; ++b) {
    CHECK_THAT(lp.col(b).segment(0, 3).array().exp().sum(), tol::near(1.0));
    CHECK_THAT(lp.col(b).segment(3, 2).array().exp().sum(), tol::near(1.0));
    CHECK(lp.col(b).allFinite());
  }
  CHECK_THAT(std::exp(lp(0, 1)), tol::near(0.5));
}

TEST_CASE("Category frequencies match the probabilities (chi-square)", "[categorical]") {
  Mat logits(5, 1), lp;
  logits << std::log(0.2), std::log(0.5), std::log(0.3), std::log(0.05), std::log(0.95);
  categorical::log_softmax(logits, choices, offsets, lp);
  const int n = 50000;
  IMat a(2, n);
  Rng rng(4);
  categorical::sample(lp, choices, offsets, n, rng, a);
  std::array<double, 3> c0{};
  std::array<double, 2> c1{};
  for (Index c = 0; c < n; ++c) {
    ++c0[static_cast<std::size_t>(a(0, c))];
    ++c1[static_cast<std::size_t>(a(1, c))];
  }
  const std::array<double, 3> p0{0.2, 0.5, 0.3};
  const std::array<double, 2> p1{0.05, 0.95};
  double chi0 = 0, chi1 = 0;
  for (std::size_t k = 0; k < 3; ++k) chi0 += (c0[k] - n * p0[k]) * (c0[k] - n * p0[k]) / (n * p0[k]);
  for (std::size_t k = 0; k < 2; ++k) chi1 += (c1[k] - n * p1[k]) * (c1[k] - n * p1[k]) / (n * p1[k]);
  CHECK(chi0 < 13.82);  // 99.9% quantile, 2 dof
  CHECK(chi1 < 10.83);  // 99.9% quantile, 1 dof
}

TEST_CASE("Categorical log_prob, entropy, mode and KL against direct formulas", "[categorical]") {
  Mat logits(5, 1), logits_old(5, 1), lp, lpo;
  logits << 0.1, 2.0, -1.0, 0.3, -0.3;
  logits_old << 0.0, 0.0, 0.0, 1.0, 0.0;
  categorical::log_softmax(logits, choices, offsets, lp);
  categorical::log_softmax(logits_old, choices, offsets, lpo);
  IMat a(2, 1);
  a << 2, 1;
  Row out(1);
  categorical::log_prob(lp, offsets, a, 1, out, false);
  CHECK_THAT(out(0), tol::near(lp(2, 0) + lp(4, 0)));
  categorical::entropy(lp, out, false);
  double h = 0;
  for (Index r = 0; r < 5; ++r) h -= std::exp(lp(r, 0)) * lp(r, 0);
  CHECK_THAT(out(0), tol::near(h));
  IMat m(2, 1);
  categorical::mode(logits, choices, offsets, m);
  CHECK(m(0, 0) == 1);
  CHECK(m(1, 0) == 0);
  Mat kl;
  categorical::kl(lpo, lp, choices, offsets, kl);
  double k0 = 0;
  for (Index r = 0; r < 3; ++r) k0 += std::exp(lpo(r, 0)) * (lpo(r, 0) - lp(r, 0));
  CHECK_THAT(kl(0, 0), tol::near(k0));
  CHECK(kl(1, 0) > 0);
  categorical::kl(lp, lp, choices, offsets, kl);
  CHECK(kl.cwiseAbs().maxCoeff() < 1e-15);
}

TEST_CASE("Categorical KL agrees with a Monte-Carlo estimate", "[categorical]") {
  Mat lo(5, 1), ln(5, 1), lpo, lpn;
  lo << 0.5, -0.5, 1.0, 0.0, 2.0;
  ln << -1.0, 0.5, 0.2, 1.0, 0.0;
  categorical::log_softmax(lo, choices, offsets, lpo);
  categorical::log_softmax(ln, choices, offsets, lpn);
  Mat kl;
  categorical::kl(lpo, lpn, choices, offsets, kl);
  const int n = 200000;
  IMat a(2, n);
  Rng rng(9);
  categorical::sample(lpo, choices, offsets, n, rng, a);
  Row po(n), pn(n);
  categorical::log_prob(lpo, offsets, a, n, po, false);
  categorical::log_prob(lpn, offsets, a, n, pn, false);
  const Row d = po - pn;  // MC of the sum over dims of the per-dim KLs
  const double mean = d.mean();
  const double se = std::sqrt((d.array() - mean).square().sum() / (n - 1) / n);
  CHECK(std::abs(mean - kl.sum()) < 5 * se);
}
