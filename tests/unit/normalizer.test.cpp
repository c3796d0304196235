// SPDX-License-Identifier: Apache-2.0
// ObservationNormalizer: Welford's running mean and variance against a two-pass computation,
// the transform clip((o - mean) / sqrt(var + 1e-8)), identity before the first observation,
// and its serialisation (round trip; impossible statistics refused).
#include <catch2/catch.hpp>

#include <hympo/core/rng.hpp>
#include <hympo/core/serialize.hpp>
#include <hympo/spaces/normalizer.hpp>

#include <cmath>
#include <vector>
#include "tolerance.hpp"

using namespace hympo;

TEST_CASE("Normalizer statistics equal a two-pass mean and variance", "[normalizer]") {
  Rng rng(GENERATE(1, 2));
  const Index d = 3, n = 5000;
  ObservationNormalizer norm(d, 10.0);
  std::vector<Eigen::VectorXd> xs;
  for (Index k = 0; k < n; ++k) {
    // Offsets far from zero test the numerics (a naive sum of squares loses digits there).
    Eigen::VectorXd x(d);
    x << 1e4 + 3.0 * rng.normal(), -2.0 + 0.01 * rng.normal(), rng.uniform(0.0, 1.0);
    xs.push_back(x);
    norm.update(x.cast<float>().eval());
  }
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(d), var = Eigen::VectorXd::Zero(d);
  for (const auto& x : xs) mean += x.cast<float>().cast<double>();
  mean /= static_cast<double>(n);
  for (const auto& x : xs) var += (x.cast<float>().cast<double>() - mean).array().square().matrix();
  var /= static_cast<double>(n);
  CHECK(norm.count() == n);
  for (Index i = 0; i < d; ++i) {
    CHECK_THAT(norm.mean()(i), tol::near(mean(i), 1e-12, 1e-12));
    CHECK_THAT(norm.variance()(i), tol::near(var(i), 1e-9, 1e-15));
  }
  // The transform of a column, against the formula.
  MatrixXT<float> m(d, 2);
  m << 1e4f + 3.0f, 1e4f, -2.0f, -1.0f, 0.5f, 0.25f;
  MatrixXT<float> want(d, 2);
  for (Index c = 0; c < 2; ++c)
    for (Index i = 0; i < d; ++i)
      want(i, c) = static_cast<float>(std::clamp((m(i, c) - mean(i)) / std::sqrt(var(i) + 1e-8), -10.0, 10.0));
  norm.apply(m);
  for (Index c = 0; c < 2; ++c)
    for (Index i = 0; i < d; ++i) CHECK_THAT(m(i, c), tol::near(want(i, c), 1e-5, 1e-5));
  CHECK(m(1, 1) == 10.0f);  // (-1 - -2) / 0.01 = 100: clipped
}

TEST_CASE("Normalizer: identity before the first observation, round trip, bad state refused", "[normalizer]") {
  ObservationNormalizer norm(2, 5.0);
  MatrixXT<float> m(2, 1);
  m << 3.0f, -7.0f;
  MatrixXT<float> same = m;
  norm.apply(same);
  CHECK(same(0) == 3.0f);
  CHECK(same(1) == -5.0f);  // the clip applies from the start
  for (int i = 0; i < 10; ++i) norm.update(Eigen::Vector2f(static_cast<float>(i), static_cast<float>(2 * i)));
  io::Writer w;
  norm.save_state(w);
  ObservationNormalizer back(2, 1.0);
  io::Reader r(w.data(), "normalizer");
  back.load_state(r);
  CHECK(back == norm);
  MatrixXT<float> a = m, b = m;
  norm.apply(a);
  back.apply(b);
  CHECK(a == b);
  // A negative squared deviation is impossible: refused, naming it.
  io::Writer bad;
  bad.put<std::int64_t>(4);
  bad.put<double>(5.0);
  bad.matrix(Eigen::VectorXd::Zero(2));
  bad.matrix(Eigen::VectorXd::Constant(2, -1.0));
  ObservationNormalizer x(2, 1.0);
  io::Reader rb(bad.data(), "forged");
  CHECK_THROWS_WITH(x.load_state(rb), Catch::Contains("impossible observation normalizer"));
  CHECK_THROWS_AS(ObservationNormalizer(2, 0.0), ConfigError);
  CHECK_THROWS_AS(norm.update(Eigen::Vector3f::Zero()), DimensionError);
}
