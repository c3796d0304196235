/// @file types.hpp
/// The default scalar type and the Eigen aliases used throughout hympo.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>

namespace hympo {

/// The library-wide default scalar. Define HYMPO_SCALAR before including hympo to change it
/// (e.g. `-DHYMPO_SCALAR=double`); every class template also takes the scalar as a parameter.
#ifdef HYMPO_SCALAR
using Scalar = HYMPO_SCALAR;
#else
using Scalar = float;
#endif

using Index = Eigen::Index;

template <class S = Scalar>
using VectorXT = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <class S = Scalar>
using RowVectorXT = Eigen::Matrix<S, 1, Eigen::Dynamic>;
template <class S = Scalar>
using MatrixXT = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;

/// Dynamic vector and matrix of the default scalar (observations, bounds).
using VectorX = VectorXT<Scalar>;
using MatrixX = MatrixXT<Scalar>;
using RowVectorX = RowVectorXT<Scalar>;

/// Per-state masks of the categorical choices: one row per logit (every categorical dimension's
/// choices in order), one column per state; 1 valid, 0 invalid. Empty: every choice valid.
using ActionMask = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic>;
/// One state's mask (TimeStep::action_mask, Agent::act(obs, mask)): an entry per logit, in the
/// same order; nonzero valid, 0 invalid. Empty: every choice valid.
using ChoiceMask = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 1>;

/// Read-only and writable views of a column-major matrix (or a column block of one).
template <class S>
using ConstMatRef = Eigen::Ref<const MatrixXT<S>, 0, Eigen::OuterStride<>>;
template <class S>
using MatRef = Eigen::Ref<MatrixXT<S>, 0, Eigen::OuterStride<>>;

}  // namespace hympo
