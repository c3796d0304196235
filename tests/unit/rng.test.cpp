// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <hympo/core/rng.hpp>

#include <array>
#include <cmath>
#include "tolerance.hpp"

using hympo::Rng;

TEST_CASE("Same seed, same sequence - different seeds or streams differ", "[rng]") {
  Rng a(42), b(42), c(43), d(42, 1);
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next_u64();
    CHECK(x == b.next_u64());
    CHECK(x != c.next_u64());
    CHECK(x != d.next_u64());
  }
}

TEST_CASE("Known first outputs pin the algorithm across compilers", "[rng]") {
  // Recorded from the first implementation (identical with g++ 12 and clang 14). A change here
  // changes every seeded result in hympo, so it must be deliberate.
  Rng r(1);
  CHECK(r.next_u64() == 3986457179768683244ull);
  CHECK(r.next_u64() == 4918436297853093903ull);
  CHECK_THAT(r.normal(), tol::near(-1.161539332133428, 1e-15));
}

TEST_CASE("Uniform and normal moments match within 5 standard errors", "[rng]") {
  Rng r(7);
  constexpr int n = 200000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0, sn4 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    su += u;
    su2 += u * u;
    const double z = r.normal();
    sn += z;
    sn2 += z * z;
    sn4 += z * z * z * z;
  }
  // Standard errors: mean of U(0,1): sqrt(1/12/n); mean of N(0,1): 1/sqrt(n); E z^2: sqrt(2/n).
  CHECK(std::abs(su / n - 0.5) < 5 * std::sqrt(1.0 / 12 / n));
  CHECK(std::abs(su2 / n - 1.0 / 3) < 5 * std::sqrt(4.0 / 45 / n));
  CHECK(std::abs(sn / n) < 5 / std::sqrt(double(n)));
  CHECK(std::abs(sn2 / n - 1) < 5 * std::sqrt(2.0 / n));
  CHECK(std::abs(sn4 / n - 3) < 5 * std::sqrt(96.0 / n));  // Var(z^4) = 105 - 9
}

TEST_CASE("uniform_int is uniform (chi-square, 9 dof) and in range", "[rng]") {
  Rng r(3);
  std::array<int, 10> counts{};
  constexpr int n = 100000;
  for (int i = 0; i < n; ++i) {
    const auto k = r.uniform_int(10);
    REQUIRE(k < 10);
    ++counts[k];
  }
  double chi2 = 0;
  for (int c : counts) chi2 += (c - n / 10.0) * (c - n / 10.0) / (n / 10.0);
  CHECK(chi2 < 27.88);  // 99.9% quantile of chi-square with 9 degrees of freedom
}

TEST_CASE("State save and restore reproduces the sequence, including the cached normal", "[rng]") {
  Rng r(11);
  r.normal();  // leaves a spare normal in the state
  const auto st = r.state();
  const double x1 = r.normal(), x2 = r.normal();
  Rng s(999);
  s.set_state(st);
  CHECK(s.normal() == x1);
  CHECK(s.normal() == x2);
}

TEST_CASE("split gives an independent stream and advances the parent", "[rng]") {
  Rng parent(5);
  Rng copy = parent;
  Rng child = parent.split();
  CHECK_FALSE(parent == copy);
  // Child and parent streams are uncorrelated: sample correlation of 20000 uniforms is small.
  constexpr int n = 20000;
  double sxy = 0, sx = 0, sy = 0, sxx = 0, syy = 0;
  for (int i = 0; i < n; ++i) {
    const double x = parent.uniform(), y = child.uniform();
    sx += x, sy += y, sxy += x * y, sxx += x * x, syy += y * y;
  }
  const double cov = sxy / n - sx / n * sy / n;
  const double corr = cov / std::sqrt((sxx / n - sx / n * sx / n) * (syy / n - sy / n * sy / n));
  CHECK(std::abs(corr) < 5 / std::sqrt(double(n)));
}
