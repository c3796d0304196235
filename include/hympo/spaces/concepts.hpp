/// @file concepts.hpp
/// The `ActionSpace` concept: what every action-space type (`Continuous<N>`, `Categorical<K>`,
/// `HybridSpace<...>`, or one of your own) exposes at compile time.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <concepts>
#include <cstddef>

namespace hympo {

/// A compile-time description of an action space: sizes of its continuous part, its discrete
/// part (one categorical per dimension, `choices[j]` options for dimension j), and the sizes of
/// the encodings networks use (`logits_dims` = sum of choices = `onehot_dims`).
template <class T>
concept ActionSpace = requires {
  { T::continuous_dims } -> std::convertible_to<int>;
  { T::discrete_dims } -> std::convertible_to<int>;
  { T::logits_dims } -> std::convertible_to<int>;
  { T::onehot_dims } -> std::convertible_to<int>;
  { T::choices } -> std::convertible_to<std::array<int, static_cast<std::size_t>(T::discrete_dims)>>;
}
&&(T::continuous_dims >= 0) && (T::discrete_dims >= 0) && (T::continuous_dims + T::discrete_dims > 0);

}  // namespace hympo
