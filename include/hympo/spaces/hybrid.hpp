/// @file hybrid.hpp
/// `HybridSpace<Parts...>`: the product of continuous and categorical parts. Continuous dims are
/// concatenated in declaration order, and so are the discrete dims; a part may itself be a
/// HybridSpace (it is flattened), which is how environment wrappers append dimensions.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstddef>
#include <string>

#include "hympo/spaces/categorical.hpp"
#include "hympo/spaces/concepts.hpp"
#include "hympo/spaces/continuous.hpp"

namespace hympo {

namespace detail {
template <class... Parts>
constexpr auto concat_choices() {
  constexpr std::size_t total = (std::size_t{0} + ... + static_cast<std::size_t>(Parts::discrete_dims));
  std::array<int, total> out{};
  std::size_t i = 0;
  (
      [&] {
        for (int k : Parts::choices) out[i++] = k;
      }(),
      ...);
  return out;
}

template <std::size_t D>
constexpr std::array<int, D> prefix_offsets(const std::array<int, D>& sizes) {
  std::array<int, D> off{};
  int acc = 0;
  for (std::size_t j = 0; j < D; ++j) {
    off[j] = acc;
    acc += sizes[j];
  }
  return off;
}

template <std::size_t D>
constexpr int max_of(const std::array<int, D>& a) {
  int m = 0;
  for (int v : a) m = v > m ? v : m;
  return m;
}
}  // namespace detail

template <class... Parts>
struct HybridSpace {
  static_assert(sizeof...(Parts) > 0,
                "hympo::HybridSpace<>: give at least one part, e.g. HybridSpace<Continuous<2>, Categorical<3>>");
  static_assert((StaticActionSpace<Parts> && ...),
                "hympo::HybridSpace<Parts...>: every part must be Continuous<N>, Categorical<K> or a HybridSpace");

  static constexpr int continuous_dims = (0 + ... + Parts::continuous_dims);
  static constexpr int discrete_dims = (0 + ... + Parts::discrete_dims);
  /// Number of choices of each discrete dimension, in declaration order.
  static constexpr std::array<int, static_cast<std::size_t>(discrete_dims)> choices =
      detail::concat_choices<Parts...>();
  static constexpr int logits_dims = (0 + ... + Parts::logits_dims);
  static constexpr int onehot_dims = logits_dims;
};

/// Offset of each discrete dimension's block in the logits (and one-hot) vector.
template <StaticActionSpace Space>
inline constexpr auto logits_offsets = detail::prefix_offsets(Space::choices);

/// The largest number of choices of any discrete dimension (0 for a purely continuous space).
template <StaticActionSpace Space>
inline constexpr int max_choices = detail::max_of(Space::choices);

/// A short text that identifies a space's shape, e.g. "c4;d2,3" (checkpoint headers).
template <StaticActionSpace Space>
std::string space_signature() {
  std::string s = "c";  // appended piecewise: GCC 12's -Wrestrict misfires on "a" + std::string (bug 105329)
  s += std::to_string(Space::continuous_dims);
  s += ";d";
  for (std::size_t j = 0; j < Space::choices.size(); ++j) {
    if (j) s += ',';
    s += std::to_string(Space::choices[j]);
  }
  return s;
}

}  // namespace hympo
