// SPDX-License-Identifier: Apache-2.0
// StaticSizes (manif's habit): the composite's sizes are the sums of its parts, checked at compile time.
#include <catch2/catch.hpp>

#include <hympo/spaces/spaces.hpp>

using namespace hympo;

namespace {
using Gripper = HybridSpace<Continuous<4>, Categorical<2>>;
static_assert(Gripper::continuous_dims == 4 && Gripper::discrete_dims == 1);
static_assert(Gripper::choices == std::array<int, 1>{2});
static_assert(Gripper::logits_dims == 2 && Gripper::onehot_dims == 2);

using Mixed = HybridSpace<Categorical<3>, Continuous<2>, Categorical<5>, Continuous<1>, Categorical<2>>;
static_assert(Mixed::continuous_dims == 3);
static_assert(Mixed::discrete_dims == 3);
static_assert(Mixed::choices == std::array<int, 3>{3, 5, 2});  // declaration order
static_assert(Mixed::logits_dims == 10 && Mixed::onehot_dims == 10);
static_assert(logits_offsets<Mixed> == std::array<int, 3>{0, 3, 8});
static_assert(max_choices<Mixed> == 5);

// Nested HybridSpaces flatten (wrappers append parts this way).
using Nested = HybridSpace<Mixed, Categorical<2>>;
static_assert(Nested::continuous_dims == 3 && Nested::discrete_dims == 4);
static_assert(Nested::choices == std::array<int, 4>{3, 5, 2, 2});

// Single parts are spaces on their own.
static_assert(ActionSpace<Continuous<1>> && ActionSpace<Categorical<7>>);
static_assert(Continuous<6>::discrete_dims == 0 && Continuous<6>::logits_dims == 0);
static_assert(Categorical<7>::continuous_dims == 0 && Categorical<7>::logits_dims == 7);

// Pure spaces.
using PureC = HybridSpace<Continuous<3>>;
using PureD = HybridSpace<Categorical<3>, Categorical<4>>;
static_assert(PureC::discrete_dims == 0 && PureC::choices.empty() && max_choices<PureC> == 0);
static_assert(PureD::continuous_dims == 0 && PureD::logits_dims == 7);

static_assert(!ActionSpace<int>);
struct NoDims {
  static constexpr int continuous_dims = 0;
  static constexpr int discrete_dims = 0;
  static constexpr std::array<int, 0> choices{};
  static constexpr int logits_dims = 0;
  static constexpr int onehot_dims = 0;
};
static_assert(!ActionSpace<NoDims>, "a space with no dimensions at all is rejected");
}  // namespace

TEST_CASE("StaticSizes: the sizes above are checked at compile time", "[spaces]") {
  // Every assertion of this file is a static_assert; reaching here means they all held.
  CHECK(Mixed::choices[1] == 5);
}

TEST_CASE("space_signature names the shape", "[spaces]") {
  CHECK(space_signature<Mixed>() == "c3;d3,5,2");
  CHECK(space_signature<PureC>() == "c3;d");
  CHECK(space_signature<Gripper>() != space_signature<HybridSpace<Continuous<4>, Categorical<3>>>());
}
