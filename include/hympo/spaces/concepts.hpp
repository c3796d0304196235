/// @file concepts.hpp
/// The `ActionSpace` concept: what every action-space type (`Continuous<N>`, `Categorical<K>`,
/// `HybridSpace<...>`, or one of your own) exposes at compile time, and `DynamicSpace`, the one
/// space whose sizes are known only at run time (as Eigen's `Dynamic`).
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
concept StaticActionSpace = requires {
  { T::continuous_dims } -> std::convertible_to<int>;
  { T::discrete_dims } -> std::convertible_to<int>;
  { T::logits_dims } -> std::convertible_to<int>;
  { T::onehot_dims } -> std::convertible_to<int>;
  { T::choices } -> std::convertible_to<std::array<int, static_cast<std::size_t>(T::discrete_dims)>>;
}
&&(T::continuous_dims >= 0) && (T::discrete_dims >= 0) && (T::continuous_dims + T::discrete_dims > 0);

/// A size known only at run time (Eigen's convention: -1).
inline constexpr int Dynamic = -1;

/// The run-time-sized action space: its continuous dimensions and the choices of each
/// categorical dimension are given at construction (a `SpaceShape`, usually from
/// `SpaceSpec::action_choices` and the size of the action bounds). It serves Python, where a
/// gymnasium space is known only when the program runs, and any space a program does not want
/// to compile a learner for. Everything that takes a compile-time space takes this one, and
/// gives the same bits for the same shape and seed (tests/unit/dynamic_space.test.cpp).
struct DynamicSpace {
  static constexpr int continuous_dims = Dynamic;
  static constexpr int discrete_dims = Dynamic;
  static constexpr int logits_dims = Dynamic;
  static constexpr int onehot_dims = Dynamic;
};

/// Is `T` the run-time-sized space?
template <class T>
inline constexpr bool is_dynamic_space = std::same_as<T, DynamicSpace>;

/// Any action space: a compile-time one or `DynamicSpace`.
template <class T>
concept ActionSpace = StaticActionSpace<T> || is_dynamic_space<T>;

}  // namespace hympo
