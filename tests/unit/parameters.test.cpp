// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <hympo/nn/parameters.hpp>

#include <sstream>

using namespace hympo;

TEST_CASE("ParamLayout hands out consecutive ranges", "[parameters]") {
  nn::ParamLayout l;
  CHECK(l.reserve(3) == 0);
  CHECK(l.reserve(5) == 3);
  CHECK(l.size == 8);
  nn::Parameters<float> p(l);
  CHECK(p.size() == 8);
  CHECK(p.grad.size() == 8);
  CHECK(p.view().size() == 8);
}

TEST_CASE("copy_values_from copies into a target of the same layout, rejects others", "[parameters]") {
  nn::ParamLayout l;
  l.reserve(4);
  nn::Parameters<double> a(l), b(l);
  a.value << 1, 2, 3, 4;
  b.copy_values_from(a);
  CHECK(b.value == a.value);
  nn::ParamLayout l2;
  l2.reserve(5);
  nn::Parameters<double> c(l2);
  CHECK_THROWS_AS(c.copy_values_from(a), DimensionError);
}

TEST_CASE("write/read round-trip - a mismatched or truncated stream changes nothing", "[parameters]") {
  nn::ParamLayout l;
  l.reserve(3);
  nn::Parameters<float> a(l), b(l);
  a.value << 1.5f, -2, 3;
  std::stringstream ss;
  a.write(ss);
  b.read(ss);
  CHECK(b.value == a.value);

  std::string bytes;
  {
    std::stringstream s2;
    a.write(s2);
    bytes = s2.str();
  }
  nn::Parameters<float> c(l);
  c.value.setConstant(7);
  std::stringstream truncated(bytes.substr(0, bytes.size() - 2));
  CHECK_THROWS_WITH(c.read(truncated), Catch::Contains("stream ended"));
  CHECK(c.value == VectorXT<float>::Constant(3, 7));
  nn::ParamLayout l4;
  l4.reserve(4);
  nn::Parameters<float> d(l4);
  std::stringstream s3(bytes);
  CHECK_THROWS_WITH(d.read(s3), Catch::Contains("stored parameter count 3, network has 4"));
}
