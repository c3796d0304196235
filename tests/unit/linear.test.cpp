// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <hympo/nn/linear.hpp>

#include "finite_diff.hpp"
#include "seed.hpp"

using namespace hympo;
using Mat = MatrixXT<double>;

TEST_CASE("Linear forward is W x + b", "[linear]") {
  nn::ParamLayout layout;
  nn::Linear<double> lin(layout, 3, 2);
  nn::Parameters<double> p(layout);
  Rng rng = hympo_test::test_rng(1);  // any draw: follows --rng-seed
  lin.init(p, rng);
  lin.bias(p.value) << 0.5, -1;
  const Mat x = Mat::Random(3, 4);
  Mat y;
  nn::GemmWorkspace<double> ws;
  lin.forward(p, x, y, ws);
  const Mat want = (lin.weight(p.value) * x).colwise() + VectorXT<double>(lin.bias(p.value));
  CHECK((y - want).cwiseAbs().maxCoeff() < 1e-14);
  // Fan-in init bound 1/sqrt(in).
  CHECK(lin.weight(p.value).cwiseAbs().maxCoeff() <= 1 / std::sqrt(3.0));
}

TEST_CASE("Linear backward matches central differences (weights, bias, input)", "[linear][gradient]") {
  nn::ParamLayout layout;
  nn::Linear<double> lin(layout, 4, 3);
  nn::Parameters<double> p(layout);
  Rng rng = hympo_test::test_rng(2);  // any draw: follows --rng-seed
  lin.init(p, rng);
  lin.bias(p.value).setRandom();
  Mat x = Mat::Random(4, 5);
  const Mat r = Mat::Random(3, 5);  // L = sum(r .* y), dL/dy = r
  nn::GemmWorkspace<double> ws;
  Mat y, dx;
  auto loss = [&] {
    lin.forward(p, x, y, ws);
    return (r.array() * y.array()).sum();
  };
  loss();
  p.zero_grad();
  lin.backward(p, x, r, &dx, ws);
  const VectorXT<double> fd = test::numeric_gradient<VectorXT<double>>(loss, p.value);
  CHECK(test::relative_error(p.grad, fd) < 1e-5);
  Eigen::Map<VectorXT<double>> xf(x.data(), x.size());
  VectorXT<double> xv = xf;
  auto loss_x = [&] {
    xf = xv;
    return loss();
  };
  const VectorXT<double> fdx = test::numeric_gradient<VectorXT<double>>(loss_x, xv);
  xf = xv;
  const Eigen::Map<const VectorXT<double>> dxf(dx.data(), dx.size());
  CHECK(test::relative_error(dxf, fdx) < 1e-5);
}

TEST_CASE("Linear rejects inputs of the wrong size", "[linear]") {
  nn::ParamLayout layout;
  nn::Linear<float> lin(layout, 4, 3);
  nn::Parameters<float> p(layout);
  MatrixXT<float> x(5, 2), y;
  nn::GemmWorkspace<float> ws;
  CHECK_THROWS_WITH(lin.forward(p, x, y, ws), Catch::Contains("Linear::forward: input (rows) has 5, expected 4"));
}
