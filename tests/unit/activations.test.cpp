// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <hympo/nn/activations.hpp>

#include "finite_diff.hpp"
#include "tolerance.hpp"

using namespace hympo;
using Mat = MatrixXT<double>;

template <class Act>
void check_activation() {
  Mat z = Mat::Random(7, 3) * 3;
  const Mat r = Mat::Random(7, 3);
  auto loss = [&] {
    Mat y = z;
    Act::forward(y);
    return (r.array() * y.array()).sum();
  };
  Mat y = z;
  Act::forward(y);
  Mat d = r;
  Act::backward(y, d);
  Eigen::Map<VectorXT<double>> zf(z.data(), z.size());
  VectorXT<double> zv = zf;
  auto lz = [&] {
    zf = zv;
    return loss();
  };
  const VectorXT<double> fd = test::numeric_gradient<VectorXT<double>>(lz, zv);
  const Eigen::Map<const VectorXT<double>> df(d.data(), d.size());
  CHECK(test::relative_error(df, fd) < 1e-5);
}

TEST_CASE("tanh backward matches central differences", "[activations][gradient]") { check_activation<nn::Tanh>(); }
TEST_CASE("ELU backward matches central differences", "[activations][gradient]") { check_activation<nn::Elu>(); }

TEST_CASE("ELU values", "[activations]") {
  Mat z(1, 3);
  z << -1, 0, 2;
  nn::Elu::forward(z);
  CHECK_THAT(z(0, 0), tol::near(std::exp(-1.0) - 1));
  CHECK(z(0, 1) == 0);
  CHECK(z(0, 2) == 2);
}
