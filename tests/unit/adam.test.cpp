// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <hympo/nn/adam.hpp>
#include "tolerance.hpp"

using namespace hympo;

TEMPLATE_TEST_CASE("Adam reaches the minimum of an ill-conditioned quadratic", "[adam]", float, double) {
  // f(x) = 1/2 sum_i h_i (x_i - c_i)^2, curvatures spanning 4 orders of magnitude.
  VectorXT<TestType> h(4), c(4), x = VectorXT<TestType>::Zero(4);
  h << 100, 1, 0.1, 0.01;
  c << 1, -2, 3, 0.5;
  nn::Adam<TestType> adam(4, {.learning_rate = 0.05});
  for (int t = 0; t < 20000; ++t) {
    const VectorXT<TestType> g = h.cwiseProduct(x - c);
    adam.step(x, g);
  }
  CHECK((x - c).cwiseAbs().maxCoeff() < 1e-2);
  CHECK(adam.steps() == 20000);
}

TEST_CASE("Adam's first step moves each coordinate by the learning rate", "[adam]") {
  VectorXT<double> x = VectorXT<double>::Zero(3), g(3);
  g << 5, -0.001, 1e4;
  nn::Adam<double> adam(3, {.learning_rate = 0.01, .epsilon = 1e-12});
  adam.step(x, g);
  CHECK_THAT(x(0), tol::near(-0.01));
  CHECK_THAT(x(1), tol::near(0.01));
  CHECK_THAT(x(2), tol::near(-0.01));
}

TEST_CASE("Adam state round-trips", "[adam]") {
  VectorXT<double> x = VectorXT<double>::Ones(2), g(2);
  g << 1, 2;
  nn::Adam<double> a(2, {}), b(2, {});
  a.step(x, g);
  b.set_state(a.first_moment(), a.second_moment(), a.steps());
  VectorXT<double> xa = x, xb = x;
  a.step(xa, g);
  b.step(xb, g);
  CHECK(xa == xb);
}

TEST_CASE("AdamConfig validation names the field and range", "[adam]") {
  CHECK_THROWS_WITH((nn::AdamConfig{.learning_rate = -1}.validate()), Catch::Contains("AdamConfig.learning_rate"));
  CHECK_THROWS_WITH((nn::AdamConfig{.beta1 = 1.0}.validate()), Catch::Contains("beta1") && Catch::Contains("[0, 1)"));
  CHECK_THROWS_WITH((nn::AdamConfig{.beta2 = -0.1}.validate()), Catch::Contains("beta2"));
  CHECK_THROWS_WITH((nn::AdamConfig{.epsilon = 0}.validate()), Catch::Contains("epsilon"));
  CHECK_THROWS_AS((nn::Adam<float>(3, {.learning_rate = 0})), ConfigError);
}
