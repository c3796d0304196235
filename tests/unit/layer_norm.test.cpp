// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <hympo/nn/layer_norm.hpp>

#include "finite_diff.hpp"

using namespace hympo;
using Mat = MatrixXT<double>;

TEST_CASE("LayerNorm output has zero mean and unit variance per column before gain and bias", "[layer_norm]") {
  nn::ParamLayout layout;
  nn::LayerNorm<double> ln(layout, 6, 0.0);
  nn::Parameters<double> p(layout);
  ln.init(p);
  Mat x = Mat::Random(6, 3) * 4;
  x.row(0).array() += 10;
  Mat y(6, 3);
  RowVectorXT<double> is;
  ln.forward(p, x, is, y);
  for (Index c = 0; c < 3; ++c) {
    CHECK(std::abs(y.col(c).mean()) < 1e-12);
    CHECK(y.col(c).squaredNorm() / 6 == Approx(1.0));
  }
}

TEST_CASE("LayerNorm backward matches central differences (gain, bias, input)", "[layer_norm][gradient]") {
  nn::ParamLayout layout;
  nn::LayerNorm<double> ln(layout, 5);
  nn::Parameters<double> p(layout);
  p.value.setRandom();
  Mat x = Mat::Random(5, 4);
  const Mat r = Mat::Random(5, 4);
  Mat xh, y(5, 4);
  RowVectorXT<double> is;
  auto loss = [&] {
    xh = x;
    ln.forward(p, xh, is, y);
    return (r.array() * y.array()).sum();
  };
  loss();
  p.zero_grad();
  Mat d = r;
  ln.backward(p, xh, is, d);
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
  const Eigen::Map<const VectorXT<double>> df(d.data(), d.size());
  CHECK(test::relative_error(df, fdx) < 1e-5);
}
