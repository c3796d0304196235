/// @file action.hpp
/// `Action<Space>` (one action) and `ActionBatch<Space>` (M actions, one per column). For
/// `DynamicSpace` the sizes come from a `SpaceShape` given at construction (or `set_shape`).
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <type_traits>
#include <vector>

#include "hympo/core/error.hpp"
#include "hympo/core/types.hpp"
#include "hympo/spaces/concepts.hpp"
#include "hympo/spaces/shape.hpp"

namespace hympo {

namespace detail {
/// The discrete part of one action: a std::array for a compile-time space, a std::vector for
/// DynamicSpace.
template <class Space>
struct discrete_storage {
  using type = std::array<int, static_cast<std::size_t>(Space::discrete_dims)>;
};
template <>
struct discrete_storage<DynamicSpace> {
  using type = std::vector<int>;
};
}  // namespace detail

/// One action: `.continuous` is a fixed-size Eigen vector (size 0 for a purely discrete
/// space; dynamic for DynamicSpace), `.discrete` holds the chosen index of each categorical
/// dimension.
template <ActionSpace Space, class S = Scalar>
struct Action {
  using space = Space;
  static constexpr int continuous_dims = Space::continuous_dims;
  static constexpr int discrete_dims = Space::discrete_dims;

  Eigen::Matrix<S, Space::continuous_dims, 1> continuous = zero_continuous();
  typename detail::discrete_storage<Space>::type discrete{};

  Action() = default;
  /// An action of `shape` (zeros): the way to make one of DynamicSpace.
  explicit Action(const SpaceShape& shape) {
    if constexpr (is_dynamic_space<Space>) {
      continuous = Eigen::Matrix<S, Eigen::Dynamic, 1>::Zero(shape.continuous());
      discrete.assign(static_cast<std::size_t>(shape.discrete()), 0);
    } else {
      (void)StaticShape<Space>(shape);
    }
  }

  friend bool operator==(const Action& a, const Action& b) {
    return a.continuous == b.continuous && a.discrete == b.discrete;
  }

 private:
  static Eigen::Matrix<S, Space::continuous_dims, 1> zero_continuous() {
    if constexpr (is_dynamic_space<Space>)
      return {};
    else
      return Eigen::Matrix<S, Space::continuous_dims, 1>::Zero();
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
  /// A batch of `shape` with m columns (DynamicSpace's constructor; a compile-time space checks
  /// that the shape is its own).
  ActionBatch(const ShapeOf<Space>& shape, Index m) {
    set_shape(shape);
    resize(m);
  }

  /// Sets the dimensions (DynamicSpace; a no-op for a compile-time space) and empties the batch.
  void set_shape(const ShapeOf<Space>& shape) {
    if constexpr (is_dynamic_space<Space>) {
      dc_ = shape.continuous();
      dd_ = shape.discrete();
      continuous.resize(dc_, 0);
      discrete.resize(dd_, 0);
    } else {
      (void)shape;
    }
  }
  /// Continuous and discrete dimensions.
  Index continuous_rows() const {
    if constexpr (is_dynamic_space<Space>)
      return dc_;
    else
      return continuous_dims;
  }
  Index discrete_rows() const {
    if constexpr (is_dynamic_space<Space>)
      return dd_;
    else
      return discrete_dims;
  }

  /// Resizes to m columns; a no-op (no allocation) when the size is unchanged.
  void resize(Index m) {
    if constexpr (is_dynamic_space<Space>) {
      if (dc_ < 0) throw Error("ActionBatch<DynamicSpace>: resize before set_shape (the batch has no dimensions yet)");
    }
    continuous.resize(continuous_rows(), m);
    discrete.resize(discrete_rows(), m);
  }
  Index cols() const { return discrete_rows() > 0 ? discrete.cols() : continuous.cols(); }

  Action<Space, S> get(Index i) const {
    Action<Space, S> a;
    get(i, a);
    return a;
  }
  /// Column i into `a` (for DynamicSpace, `a` is resized: no allocation when it has the size).
  void get(Index i, Action<Space, S>& a) const {
    if constexpr (is_dynamic_space<Space>) {
      a.continuous.resize(dc_);
      a.discrete.resize(static_cast<std::size_t>(dd_));
    }
    if (continuous_rows() > 0) a.continuous = continuous.col(i);
    for (Index j = 0; j < discrete_rows(); ++j) a.discrete[static_cast<std::size_t>(j)] = discrete(j, i);
  }
  void set(Index i, const Action<Space, S>& a) {
    if constexpr (is_dynamic_space<Space>) {
      detail::check_dim("ActionBatch::set", "action (continuous)", a.continuous.size(), dc_);
      detail::check_dim("ActionBatch::set", "action (discrete)", static_cast<long>(a.discrete.size()), dd_);
    }
    if (continuous_rows() > 0) continuous.col(i) = a.continuous;
    for (Index j = 0; j < discrete_rows(); ++j) discrete(j, i) = a.discrete[static_cast<std::size_t>(j)];
  }

 private:
  struct NoDims {
    constexpr NoDims() = default;
    constexpr explicit NoDims(Index) {}
  };
  using Dims = std::conditional_t<is_dynamic_space<Space>, Index, NoDims>;
  [[no_unique_address]] Dims dc_{-1};  // DynamicSpace: -1 until set_shape
  [[no_unique_address]] Dims dd_{-1};
};

}  // namespace hympo
