// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <hympo/nn/layer_norm.hpp>

#include <type_traits>
#include <vector>

#include "finite_diff.hpp"
#include "tolerance.hpp"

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
    CHECK_THAT(y.col(c).squaredNorm() / 6, tol::near(1.0));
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

// forward_block() handles a SIMD packet of columns at a time (statistics through a packet
// transposition) and the features a packet at a time with a padded tail. A column must get the
// same bits wherever it sits: in a full block, in a partial last block, at any memory alignment.
template <class S>
void check_position_independent(Index features) {
  nn::ParamLayout layout;
  nn::LayerNorm<S> ln(layout, features);
  nn::Parameters<S> p(layout);
  ln.init(p);
  p.value.setRandom();
  const Index W = nn::LayerNorm<S>::block_columns;
  const Index m = 3 * W + 3;  // full blocks and a partial one
  const VectorXT<S> probe = VectorXT<S>::Random(features) * S(3) + VectorXT<S>::Constant(features, S(5));
  MatrixXT<S> x = MatrixXT<S>::Random(features, m);
  const std::vector<Index> at{0, 1, W - 1, W + 2, m - 1};
  for (Index c : at) x.col(c) = probe;
  for (bool keep : {true, false}) {
    MatrixXT<S> xw = x, y(features, m);
    std::vector<S> is(static_cast<std::size_t>(m));
    for (Index c0 = 0; c0 < m; c0 += W) {
      const Index nc = std::min(W, m - c0);
      if (keep)
        ln.template forward_block<true, true>(p, xw.data() + c0 * features, features, y.data() + c0 * features,
                                              features, nc, is.data() + c0);
      else
        ln.template forward_block<true, false>(p, xw.data() + c0 * features, features, y.data() + c0 * features,
                                               features, nc, nullptr);
    }
    for (Index c : at) {
      INFO("features " << features << " column " << c << " keep_xhat " << keep);
      CHECK((y.col(c).array() == y.col(0).array()).all());
      if (keep) CHECK((xw.col(c).array() == xw.col(0).array()).all());
      if (keep) CHECK(is[static_cast<std::size_t>(c)] == is[0]);
    }
    if (!keep) CHECK((xw.array() == x.array()).all());  // inference leaves the input alone
    // And the values are LayerNorm's: tanh(g * (x - mean) / sqrt(var + eps) + b).
    const S mean = probe.mean();
    const S var = (probe.array() - mean).square().mean();
    const VectorXT<S> expect =
        (p.value.segment(0, features).array() * (probe.array() - mean) / std::sqrt(var + S(1e-5)) +
         p.value.segment(features, features).array())
            .tanh()
            .matrix();
    CHECK((y.col(0) - expect).cwiseAbs().maxCoeff() < (std::is_same_v<S, float> ? 2e-5 : 1e-12));
  }
}

TEST_CASE("LayerNorm blocks give a column the same bits wherever it sits in the batch", "[layer_norm]") {
  for (Index f : {1, 3, 16, 50, 64, 67}) {
    check_position_independent<float>(f);
    check_position_independent<double>(f);
  }
}
