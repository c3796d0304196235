// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <cmath>

#include <hympo/networks/q_network.hpp>

#include "finite_diff.hpp"

using namespace hympo;
using Space = HybridSpace<Continuous<2>, Categorical<3>, Categorical<2>>;
using Mat = MatrixXT<double>;

namespace {
template <class Sp>
ActionBatch<Sp, double> random_actions(Index m, Rng& rng) {
  ActionBatch<Sp, double> a(m);
  for (Index c = 0; c < m; ++c) {
    for (Index i = 0; i < Sp::continuous_dims; ++i) a.continuous(i, c) = rng.uniform(-1, 1);
    for (std::size_t j = 0; j < Sp::choices.size(); ++j)
      a.discrete(static_cast<Index>(j), c) =
          static_cast<int>(rng.uniform_int(static_cast<std::uint64_t>(Sp::choices[j])));
  }
  return a;
}

template <class Sp>
void check_q_gradient() {
  QNetwork<Sp, double> q(4, {.hidden = {6, 5}});
  Rng rng(1);
  q.init(rng);
  q.params().value += 0.1 * VectorXT<double>::Random(q.params().size());
  const Mat obs = Mat::Random(4, 3);
  const int n = 3;
  const auto a = random_actions<Sp>(3 * n, rng);
  const Mat r = Mat::Random(1, 3 * n);
  auto loss = [&] { return (r.array() * q.forward(obs, a, n).array()).sum(); };
  loss();
  q.params().zero_grad();
  q.backward(obs, a, n, r);
  const VectorXT<double> fd = test::numeric_gradient<VectorXT<double>>(loss, q.params().value);
  CHECK(test::relative_error(q.params().grad, fd) < 1e-5);
}
}  // namespace

TEST_CASE("Q-network with the split first layer: backward matches central differences", "[q][gradient]") {
  check_q_gradient<Space>();
}
TEST_CASE("Q-network, pure continuous: backward matches central differences", "[q][gradient]") {
  check_q_gradient<Continuous<2>>();
}
TEST_CASE("Q-network, one continuous dimension (Eigen stores 1 x M row-major): backward matches", "[q][gradient]") {
  check_q_gradient<HybridSpace<Continuous<1>, Categorical<2>>>();
}
TEST_CASE("Q-network, pure discrete: backward matches central differences", "[q][gradient]") {
  check_q_gradient<HybridSpace<Categorical<3>, Categorical<2>>>();
}

TEST_CASE("n actions per state reuse the state's observation: same Q as repeating the observation", "[q]") {
  QNetwork<Space, double> q(4, {.hidden = {8, 8}});
  Rng rng(2);
  q.init(rng);
  const Mat obs = Mat::Random(4, 2);
  const auto a = random_actions<Space>(6, rng);
  const Mat q_shared = q.forward(obs, a, 3);
  Mat obs_rep(4, 6);
  for (Index c = 0; c < 6; ++c) obs_rep.col(c) = obs.col(c / 3);
  const Mat q_rep = q.forward(obs_rep, a, 1);
  CHECK((q_shared - q_rep).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("The discrete action enters as a one-hot: changing it changes Q", "[q]") {
  QNetwork<Space, double> q(4, {.hidden = {8}});
  Rng rng(3);
  q.init(rng);
  const Mat obs = Mat::Random(4, 1);
  auto a = random_actions<Space>(3, rng);
  a.continuous.col(1) = a.continuous.col(0);
  a.continuous.col(2) = a.continuous.col(0);
  a.discrete.col(1) = a.discrete.col(0);
  a.discrete.col(2) = a.discrete.col(0);
  a.discrete(0, 1) = (a.discrete(0, 0) + 1) % 3;
  const Mat v = q.forward(obs, a, 3);
  // Equal up to rounding: a BLAS kernel (HYMPO_BLAS) may sum a batch's edge columns in another
  // order than its inner ones, so equal inputs in different columns need not give equal bits.
  CHECK(v(0, 0) == Approx(v(0, 2)).epsilon(1e-12));
  CHECK(std::abs(v(0, 0) - v(0, 1)) > 1e-6);
}

TEST_CASE("QNetwork rejects mismatched inputs", "[q]") {
  QNetwork<Space> q(4, {.hidden = {8}});
  MatrixX obs(5, 2);
  ActionBatch<Space> a(4);
  CHECK_THROWS_WITH(q.forward(obs, a, 2), Catch::Contains("observations (rows) has 5, expected 4"));
  MatrixX obs4(4, 2);
  CHECK_THROWS_WITH(q.forward(obs4, a, 3), Catch::Contains("actions (columns) has 4, expected 6"));
}

TEST_CASE("Q-network, many continuous dims (W_c a_c as a GEMM per chunk): backward matches", "[q][gradient]") {
  static_assert(QNetwork<Continuous<6>, double>::fused_continuous_dims < 6);
  check_q_gradient<HybridSpace<Continuous<6>, Categorical<3>>>();
  check_q_gradient<Continuous<7>>();
}

// A batch larger than one chunk (Mlp::chunk_columns()) gives every column the Q it gets in a
// small batch: chunk offsets, the prologue GEMM and the per-chunk output layer line up.
template <class Sp>
void check_chunked_batch() {
  QNetwork<Sp, double> q(4, {.hidden = {8, 8}});
  Rng rng(4);
  q.init(rng);
  q.params().value += 0.1 * VectorXT<double>::Random(q.params().size());
  const int n = 5;
  const Index states = 2000;  // 10000 columns: more than one chunk of 4096
  const Mat obs = Mat::Random(4, states);
  const auto a = random_actions<Sp>(states * n, rng);
  const Mat big = q.forward(obs, a, n);
  for (Index s : {Index(0), Index(818), Index(819), Index(1638), Index(1999)}) {  // around chunk edges
    ActionBatch<Sp, double> one(n);
    one.continuous = a.continuous.middleCols(s * n, n);
    one.discrete = a.discrete.middleCols(s * n, n);
    const Mat small = q.forward(obs.col(s), one, n);
    INFO("state " << s);
    CHECK((small - big.middleCols(s * n, n)).cwiseAbs().maxCoeff() < 1e-10);
  }
}

TEST_CASE("Q-network: a batch of several chunks matches small batches", "[q]") {
  check_chunked_batch<Space>();
  check_chunked_batch<HybridSpace<Continuous<6>, Categorical<3>>>();
}
