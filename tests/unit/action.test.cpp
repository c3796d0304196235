// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <hympo/spaces/spaces.hpp>

using namespace hympo;

using Gripper = HybridSpace<Continuous<4>, Categorical<2>>;

TEST_CASE("Action holds a fixed-size continuous vector and the discrete indices", "[action]") {
  Action<Gripper> a;
  STATIC_REQUIRE(decltype(a.continuous)::RowsAtCompileTime == 4);
  STATIC_REQUIRE(std::tuple_size_v<decltype(a.discrete)> == 1);
  CHECK(a.continuous.isZero());
  CHECK(a.discrete[0] == 0);
  a.continuous << 1, 2, 3, 4;
  a.discrete[0] = 1;
  Action<Gripper> b = a;
  CHECK(a == b);
  b.discrete[0] = 0;
  CHECK_FALSE(a == b);
}

TEST_CASE("ActionBatch stores M actions as columns and round-trips them", "[action]") {
  ActionBatch<Gripper, double> batch(3);
  CHECK(batch.cols() == 3);
  CHECK(batch.continuous.rows() == 4);
  CHECK(batch.discrete.rows() == 1);
  Action<Gripper, double> a;
  a.continuous << 0.5, -1, 2, 0;
  a.discrete[0] = 1;
  batch.set(2, a);
  CHECK(batch.get(2) == a);
  CHECK(batch.continuous(0, 2) == 0.5);
  CHECK(batch.discrete(0, 2) == 1);
}

TEST_CASE("Pure spaces compile the empty part away", "[action]") {
  Action<Categorical<3>> d;
  STATIC_REQUIRE(decltype(d.continuous)::RowsAtCompileTime == 0);
  d.discrete[0] = 2;
  ActionBatch<Categorical<3>> bd(4);
  bd.set(1, d);
  CHECK(bd.get(1).discrete[0] == 2);
  CHECK(bd.cols() == 4);

  ActionBatch<Continuous<2>> bc(5);
  CHECK(bc.cols() == 5);
  CHECK(bc.discrete.rows() == 0);
}
