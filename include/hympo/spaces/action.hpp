/// @file action.hpp
/// `Action<Space>` (one action) and `ActionBatch<Space>` (M actions, one per column).
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstddef>

#include "hympo/core/types.hpp"
#include "hympo/spaces/concepts.hpp"

namespace hympo {

/// One action: `.continuous` is a fixed-size Eigen vector (size 0 for a purely discrete
/// space), `.discrete` holds the chosen index of each categorical dimension.
template <ActionSpace Space, class S = Scalar>
struct Action {
  using space = Space;
  static constexpr int continuous_dims = Space::continuous_dims;
  static constexpr int discrete_dims = Space::discrete_dims;

  Eigen::Matrix<S, Space::continuous_dims, 1> continuous = Eigen::Matrix<S, Space::continuous_dims, 1>::Zero();
  std::array<int, static_cast<std::size_t>(Space::discrete_dims)> discrete{};

  friend bool operator==(const Action& a, const Action& b) {
    return a.continuous == b.continuous && a.discrete == b.discrete;
  }
};

/// M actions, one per column: `.continuous` is Dc x M, `.discrete` is Dd x M (integers).
template <ActionSpace Space, class S = Scalar>
struct ActionBatch {
  using space = Space;
  static constexpr int continuous_dims = Space::continuous_dims;
  static constexpr int discrete_dims = Space::discrete_dims;

  Eigen::Matrix<S, Space::continuous_dims, Eigen::Dynamic> continuous;
  Eigen::Matrix<int, Space::discrete_dims, Eigen::Dynamic> discrete;

  ActionBatch() = default;
  explicit ActionBatch(Index m) { resize(m); }

  /// Resizes to m columns; a no-op (no allocation) when the size is unchanged.
  void resize(Index m) {
    continuous.resize(Space::continuous_dims, m);
    discrete.resize(Space::discrete_dims, m);
  }
  Index cols() const { return discrete_dims > 0 ? discrete.cols() : continuous.cols(); }

  Action<Space, S> get(Index i) const {
    Action<Space, S> a;
    if constexpr (continuous_dims > 0) a.continuous = continuous.col(i);
    for (int j = 0; j < discrete_dims; ++j) a.discrete[static_cast<std::size_t>(j)] = discrete(j, i);
    return a;
  }
  void set(Index i, const Action<Space, S>& a) {
    if constexpr (continuous_dims > 0) continuous.col(i) = a.continuous;
    for (int j = 0; j < discrete_dims; ++j) discrete(j, i) = a.discrete[static_cast<std::size_t>(j)];
  }
};

}  // namespace hympo
