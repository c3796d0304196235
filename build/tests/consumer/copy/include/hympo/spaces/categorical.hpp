/// @file categorical.hpp
/// `Categorical<K>`: one discrete action dimension with K choices 0..K-1.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>

namespace hympo {

template <int K>
struct Categorical {
  static_assert(K >= 2, "hympo::Categorical<K>: K must be at least 2 (one choice is no decision)");
  static constexpr int continuous_dims = 0;
  static constexpr int discrete_dims = 1;
  static constexpr std::array<int, 1> choices{K};
  static constexpr int logits_dims = K;
  static constexpr int onehot_dims = K;
};

}  // namespace hympo
