// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <hympo/distributions/gaussian.hpp>

#include <cmath>
#include "tolerance.hpp"

using namespace hympo;
using Mat = MatrixXT<double>;
using Row = RowVectorXT<double>;

TEST_CASE("Gaussian sampling: per-state means and stds within 5 standard errors", "[gaussian]") {
  Mat mean(2, 2), std(2, 2);
  mean << 0.5, -3, 2, 0;
  std << 1, 0.1, 2, 0.5;
  const int n = 40000;
  Mat a(2, 2 * n);
  Rng rng(1);
  gaussian::sample(mean, std, n, rng, a);
  for (Index b = 0; b < 2; ++b) {
    const auto block = a.middleCols(b * n, n);
    for (Index i = 0; i < 2; ++i) {
      const double m = block.row(i).mean();
      const double s = std::sqrt((block.row(i).array() - m).square().sum() / (n - 1));
      const double sd = std(i, b);
      CHECK(std::abs(m - mean(i, b)) < 5 * sd / std::sqrt(double(n)));
      CHECK(std::abs(s - sd) < 5 * sd / std::sqrt(2.0 * n));  // se of the sample std ~ sigma/sqrt(2n)
    }
  }
}

TEST_CASE("Gaussian log_prob equals the closed-form density", "[gaussian]") {
  Mat mean(2, 1), std(2, 1), a(2, 3);
  mean << 0.3, -1;
  std << 0.7, 2;
  a << 0, 1, -2, 0.5, -1, 4;
  Row lp(3);
  gaussian::log_prob(mean, std, a, 3, lp, false);
  for (Index c = 0; c < 3; ++c) {
    double want = 0;
    for (Index i = 0; i < 2; ++i) {
      const double z = (a(i, c) - mean(i, 0)) / std(i, 0);
      want += std::log(std::exp(-0.5 * z * z) / (std(i, 0) * std::sqrt(2 * M_PI)));
    }
    CHECK_THAT(lp(c), tol::near(want, 1e-12));
  }
}

TEST_CASE("Gaussian KL closed forms agree with Monte-Carlo estimates", "[gaussian]") {
  Mat mu_old(1, 1), so(1, 1), mu(1, 1), s(1, 1);
  mu_old << 0.2;
  so << 0.8;
  mu << 0.9;
  s << 1.3;
  Mat klm, kls, klf;
  gaussian::kl_mean(mu_old, so, mu, klm);
  gaussian::kl_std(so, s, kls);
  gaussian::kl_full(mu_old, so, mu, s, klf);
  // MC: KL(p || q) = E_p[log p - log q], with 400k samples of p = N(mu_old, so).
  const int n = 400000;
  Mat a(1, n);
  Rng rng(2);
  gaussian::sample(mu_old, so, n, rng, a);
  auto mc_kl = [&](const Mat& m_q, const Mat& s_q) {
    Row lp(n), lq(n);
    gaussian::log_prob(mu_old, so, a, n, lp, false);
    gaussian::log_prob(m_q, s_q, a, n, lq, false);
    const Row d = lp - lq;
    const double mean = d.mean();
    const double se = std::sqrt((d.array() - mean).square().sum() / (n - 1) / n);
    return std::pair{mean, se};
  };
  const auto [m_mean, se_mean] = mc_kl(mu, so);   // mean part: sigma fixed at sigma_old
  const auto [m_std, se_std] = mc_kl(mu_old, s);  // std part: mu fixed at mu_old
  const auto [m_full, se_full] = mc_kl(mu, s);
  CHECK(std::abs(m_mean - klm(0, 0)) < 5 * se_mean);
  CHECK(std::abs(m_std - kls(0, 0)) < 5 * se_std);
  CHECK(std::abs(m_full - klf(0, 0)) < 5 * se_full);
  CHECK_THAT(klm(0, 0), tol::near(0.7 * 0.7 / (2 * 0.64)));
}

TEST_CASE("Gaussian entropy matches -E[log p] by Monte Carlo", "[gaussian]") {
  Mat mean(2, 1), std(2, 1);
  mean << 1, -1;
  std << 0.3, 3;
  Row h(1);
  gaussian::entropy(std, h, false);
  const int n = 200000;
  Mat a(2, n);
  Rng rng(3);
  gaussian::sample(mean, std, n, rng, a);
  Row lp(n);
  gaussian::log_prob(mean, std, a, n, lp, false);
  const double mc = -lp.mean();
  const double se = std::sqrt((lp.array() + mc).square().sum() / (n - 1) / n);
  CHECK(std::abs(mc - h(0)) < 5 * se);
}

TEST_CASE("softplus, its inverse and sigmoid are consistent", "[gaussian]") {
  for (double y : {1e-4, 0.1, 1.0, 5.0, 30.0})
    CHECK_THAT(gaussian::softplus(gaussian::softplus_inverse(y)), tol::near(y, 1e-10));
  for (double x : {-30.0, -2.0, 0.0, 3.0, 25.0}) {
    const double h = 1e-6;
    const double fd = (gaussian::softplus(x + h) - gaussian::softplus(x - h)) / (2 * h);
    CHECK_THAT(gaussian::sigmoid(x), tol::near(fd, 1e-6, 1e-12));
  }
  CHECK(std::isfinite(gaussian::softplus(1000.0f)));
  CHECK(gaussian::softplus(-1000.0f) >= 0.0f);
}
