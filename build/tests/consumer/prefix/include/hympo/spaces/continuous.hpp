/// @file continuous.hpp
/// `Continuous<N>`: N real-valued action dimensions (bounds are runtime values in `EnvSpec`).
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>

namespace hympo {

template <int N>
struct Continuous {
  static_assert(N >= 1, "hympo::Continuous<N>: N must be at least 1 (a space with no dimensions is meaningless)");
  static constexpr int continuous_dims = N;
  static constexpr int discrete_dims = 0;
  static constexpr std::array<int, 0> choices{};
  static constexpr int logits_dims = 0;
  static constexpr int onehot_dims = 0;
};

}  // namespace hympo
