/// @file normalizer.hpp
/// `ObservationNormalizer`: running mean and variance of observations (Welford's algorithm in
/// double) and the transform the networks see, clip((o - mean) / sqrt(var + 1e-8), +-clip),
/// as gym's / Stable-Baselines3's VecNormalize computes it. Before the first observation it is
/// the identity. The agent updates it from the acting stream only (AgentConfig::
/// normalize_observations), saves it in checkpoints and policy files, and a PolicyRunner
/// applies it frozen, exactly as the learner last saw it.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "hympo/core/error.hpp"
#include "hympo/core/linkage.hpp"
#include "hympo/core/types.hpp"

namespace hympo {

class ObservationNormalizer {
 public:
  static constexpr double kVarianceEpsilon = 1e-8;

  ObservationNormalizer() = default;
  /// dims: the observation size; clip: the bound of a normalised entry (> 0).
  ObservationNormalizer(Index dims, double clip);

  Index dims() const { return mean_.size(); }
  std::int64_t count() const { return count_; }
  double clip() const { return clip_; }
  /// Running mean and (population) variance of what update() saw.
  const Eigen::VectorXd& mean() const { return mean_; }
  Eigen::VectorXd variance() const {
    return count_ > 0 ? Eigen::VectorXd(m2_ / static_cast<double>(count_)) : Eigen::VectorXd::Ones(dims());
  }

  /// Adds one observation (any Eigen vector of dims() finite entries) to the statistics.
  template <class Obs>
  void update(const Obs& o) {
    hympo::detail::check_dim("ObservationNormalizer::update", "observation (size)", o.size(), dims());
    ++count_;
    const double n = static_cast<double>(count_);
    for (Index i = 0; i < dims(); ++i) {
      const double x = static_cast<double>(o(i));
      const double d = x - mean_(i);
      mean_(i) += d / n;
      m2_(i) += d * (x - mean_(i));
    }
    refresh();
  }

  /// Normalises every column of `m` (dims() x n, any float type) in place.
  template <class M>
  void apply(M& m) const {
    hympo::detail::check_dim("ObservationNormalizer::apply", "observations (rows)", m.rows(), dims());
    using T = typename M::Scalar;
    const T lo = static_cast<T>(-clip_), hi = static_cast<T>(clip_);
    for (Index c = 0; c < m.cols(); ++c)
      for (Index i = 0; i < dims(); ++i)
        m(i, c) = std::clamp(static_cast<T>((static_cast<double>(m(i, c)) - shift_(i)) * scale_(i)), lo, hi);
  }

  /// Copies the statistics of `o` (same dims: allocates nothing).
  void copy_from(const ObservationNormalizer& o) {
    count_ = o.count_;
    clip_ = o.clip_;
    mean_ = o.mean_;
    m2_ = o.m2_;
    scale_ = o.scale_;
    shift_ = o.shift_;
  }

  friend bool operator==(const ObservationNormalizer& a, const ObservationNormalizer& b) {
    return a.count_ == b.count_ && a.clip_ == b.clip_ && a.mean_ == b.mean_ && a.m2_ == b.m2_;
  }

  /// Checkpoints and policy files (W / R: io::Writer / io::Reader); loading needs the same dims.
  template <class W>
  void save_state(W& w) const {
    w.template put<std::int64_t>(count_);
    w.template put<double>(clip_);
    w.matrix(mean_);
    w.matrix(m2_);
  }
  template <class R>
  void load_state(R& r) {
    const auto count = r.template get<std::int64_t>("normalizer count");
    const auto clip = r.template get<double>("normalizer clip");
    Eigen::VectorXd mean(dims()), m2(dims());
    r.matrix(mean, "normalizer mean");
    r.matrix(m2, "normalizer squared deviations");
    if (count < 0 || count > (std::int64_t{1} << 62) || !(clip > 0) || !std::isfinite(clip) || !mean.allFinite() ||
        !m2.allFinite() || (m2.array() < 0).any())
      r.fail("holds an impossible observation normalizer");
    count_ = count;
    clip_ = clip;
    mean_ = mean;
    m2_ = m2;
    refresh();
  }

 private:
  void refresh() {
    if (count_ == 0) {
      scale_.setOnes();
      shift_.setZero();
      return;
    }
    const double n = static_cast<double>(count_);
    for (Index i = 0; i < dims(); ++i) {
      shift_(i) = mean_(i);
      scale_(i) = 1.0 / std::sqrt(m2_(i) / n + kVarianceEpsilon);
    }
  }

  std::int64_t count_ = 0;
  double clip_ = 10.0;
  Eigen::VectorXd mean_, m2_, scale_, shift_;
};

#if HYMPO_HEADER_DEFINITIONS  // inline header-only, else compiled once in src/hympo_kernels.cpp (core/linkage.hpp)

HYMPO_DEF ObservationNormalizer::ObservationNormalizer(Index dims, double clip) : clip_(clip) {
  if (dims < 1) throw ConfigError("ObservationNormalizer: dims = " + std::to_string(dims) + "; allowed >= 1");
  if (!(clip > 0) || !std::isfinite(clip))
    throw ConfigError("ObservationNormalizer: clip = " + std::to_string(clip) + "; allowed: finite and > 0");
  mean_.setZero(dims);
  m2_.setZero(dims);
  scale_.setOnes(dims);
  shift_.setZero(dims);
}

#endif  // HYMPO_HEADER_DEFINITIONS

}  // namespace hympo
