// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <hympo/nn/gemm.hpp>

#include <thread>
#include <vector>

using namespace hympo;

TEMPLATE_TEST_CASE("gemm accumulates op(A) op(B) for every transpose combination", "[gemm]", float, double) {
  using M = MatrixXT<TestType>;
  nn::GemmWorkspace<TestType> ws;
  for (auto [m, n, k] : {std::tuple{3, 4, 5}, std::tuple{64, 300, 70}, std::tuple{1, 513, 257}, std::tuple{129, 2, 1},
                         std::tuple{77, 1, 33}, std::tuple{1, 1, 9}, std::tuple{1, 40, 1}}) {
    const M a = M::Random(m, k), at = a.transpose(), b = M::Random(k, n), bt = b.transpose();
    const M c0 = M::Random(m, n);
    const M want = c0 + TestType(0.5) * (a * b);
    const TestType tol = std::is_same_v<TestType, float> ? TestType(1e-4) : TestType(1e-12);
    for (int t = 0; t < 4; ++t) {
      const bool ta = t & 1, tb = t & 2;
      M c = c0;
      nn::gemm(c, ta ? at : a, ta, tb ? bt : b, tb, TestType(0.5), ws);
      INFO("m=" << m << " n=" << n << " k=" << k << " ta=" << ta << " tb=" << tb);
      CHECK((c - want).cwiseAbs().maxCoeff() <= tol * (1 + want.cwiseAbs().maxCoeff()) * k);
    }
  }
}

TEST_CASE("gemm works on column blocks with an outer stride", "[gemm]") {
  using M = MatrixXT<double>;
  nn::GemmWorkspace<double> ws;
  const M a = M::Random(6, 4);
  const M big = M::Random(4, 20);
  M c = M::Zero(6, 7);
  auto blk = big.middleCols(3, 7);
  auto cb = c.leftCols(7);
  nn::gemm(cb, a, false, blk, false, 1.0, ws);
  CHECK((c - a * big.middleCols(3, 7)).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("the workspace stops growing once it has seen a product size", "[gemm]") {
  using M = MatrixXT<float>;
  nn::GemmWorkspace<float> ws;
  const M a = M::Random(200, 300), b = M::Random(300, 2000);
  M c = M::Zero(200, 2000);
  nn::gemm(c, a, false, b, false, 1.0f, ws);
  const Index bytes = ws.bytes();
#if HYMPO_BLAS_OPENBLAS
  CHECK(bytes == 0);  // OpenBLAS packs into its own buffers
#else
  CHECK(bytes > 0);
#endif
  nn::gemm(c, a, false, b, false, 1.0f, ws);
  CHECK(ws.bytes() == bytes);
}

TEST_CASE("matrix-vector products (m or n = 1) on strided rows and blocks", "[gemm]") {
  using M = MatrixXT<double>;
  nn::GemmWorkspace<double> ws;
  const M big = M::Random(5, 30);
  const auto row = big.row(2);  // 1 x 30 with stride 5 between elements
  const M w = M::Random(30, 8);
  M c = M::Random(1, 8);
  const M want = c + row * w;
  auto rb = big.middleRows(2, 1);  // the same row as a block with an outer stride
  nn::gemm(c, rb, false, w, false, 1.0, ws);
  CHECK((c - want).cwiseAbs().maxCoeff() < 1e-12);
  M out = M::Zero(12, 20);
  auto col = out.block(0, 3, 12, 1);  // a column of a bigger matrix
  const M a = M::Random(12, 30);
  nn::gemm(col, a, false, big.row(1).transpose().eval(), false, 2.0, ws);
  CHECK((out.col(3) - 2.0 * a * big.row(1).transpose()).cwiseAbs().maxCoeff() < 1e-12);
}

#if HYMPO_BLAS_OPENBLAS
TEST_CASE("gemm on OpenBLAS: one thread per call, the same bits from four threads at once", "[gemm][blas]") {
  using M = MatrixXT<float>;
  const M a = M::Random(256, 300), b = M::Random(300, 517), c0 = M::Random(256, 517);
  nn::GemmWorkspace<float> ws;
  M want = c0;
  nn::gemm(want, a, false, b, false, 0.5f, ws);
  CHECK(openblas_get_num_threads() == 1);  // set by the first product
  // The learner's pool calls gemm from its workers concurrently: each call must be correct
  // and give the single-threaded bits (the library's buffer allocator must lock).
  std::vector<M> got(4, c0);
  std::vector<int> same(4, 0);
  std::vector<std::thread> pool;
  for (int t = 0; t < 4; ++t)
    pool.emplace_back([&, t] {
      nn::GemmWorkspace<float> w;
      for (int rep = 0; rep < 20; ++rep) {
        M c = c0;
        nn::gemm(c, a, false, b, false, 0.5f, w);
        same[static_cast<std::size_t>(t)] += (c.array() == want.array()).all();
      }
    });
  for (auto& th : pool) th.join();
  for (int t = 0; t < 4; ++t) CHECK(same[static_cast<std::size_t>(t)] == 20);
  const M eigen = c0 + 0.5f * (a * b);
  CHECK((want - eigen).cwiseAbs().maxCoeff() < 1e-3f);
}
#endif
