/// @file argmax_relax.hpp
/// `ArgmaxRelax<E>`: the paper's "argmax-MPO" baseline. Each categorical dim of E with K
/// choices becomes K continuous weights in [-1, 1]; E receives the index of the largest weight.
/// Ties are broken uniformly at random: the agent clips its actions to the bounds, so with
/// many weights several sit at exactly 1 on most steps, and a lowest-index rule would bias the
/// choice towards choice 0 (about 10 of 61 weights at sigma = 1). The tie-breaking generator
/// is split from the one reset() receives, so runs stay reproducible. E's continuous dims are
/// kept first. The agent's space is purely continuous, so plain continuous MPO trains it.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>

#include "hympo/core/rng.hpp"
#include "hympo/env/env.hpp"
#include "hympo/meta/common.hpp"

namespace hympo {

template <Environment E>
class ArgmaxRelax {
  using Inner = typename E::action_space;
  static constexpr int Dc = Inner::continuous_dims;
  static constexpr int Ddi = Inner::discrete_dims;
  static_assert(Ddi >= 1, "hympo::ArgmaxRelax<E>: E has no discrete dims to relax");

 public:
  using action_space = Continuous<Dc + Inner::logits_dims>;
  using inner_type = E;

  explicit ArgmaxRelax(E env) : env_(std::move(env)) {
    const EnvSpec in = env_.spec();
    spec_ = in;
    spec_.name = "ArgmaxRelax(" + in.name + ")";
    spec_.action_low.resize(Dc + Inner::logits_dims);
    spec_.action_high.resize(Dc + Inner::logits_dims);
    spec_.action_low.head(Dc) = in.action_low;
    spec_.action_high.head(Dc) = in.action_high;
    spec_.action_low.tail(Inner::logits_dims).setConstant(-1);
    spec_.action_high.tail(Inner::logits_dims).setConstant(1);
    spec_.initial_probs = {};
  }
  ArgmaxRelax() requires std::default_initializable<E> : ArgmaxRelax(E{}) {}

  EnvSpec spec() const { return spec_; }
  TimeStep reset(Rng& rng) {
    ties_ = rng.split();
    return env_.reset(rng);
  }
  TimeStep step(const Action<action_space>& a) { return env_.step(to_inner(a, ties_)); }

  /// E's action for `a`: the argmax of each dim's weights, ties broken uniformly with `ties`.
  static Action<Inner> to_inner(const Action<action_space>& a, Rng& ties) {
    Action<Inner> out;
    for (int i = 0; i < Dc; ++i) out.continuous(i) = a.continuous(i);
    for (std::size_t j = 0; j < static_cast<std::size_t>(Ddi); ++j) {
      const int off = Dc + logits_offsets<Inner>[j];
      int best = 0, tied = 1;
      for (int q = 1; q < Inner::choices[j]; ++q) {
        const auto w = a.continuous(off + q), top = a.continuous(off + best);
        if (w > top) {
          best = q;
          tied = 1;
        } else if (w == top && ties.uniform_int(static_cast<std::uint64_t>(++tied)) == 0) {
          best = q;  // reservoir sampling: each of the tied maxima with probability 1/tied
        }
      }
      out.discrete[j] = best;
    }
    return out;
  }

  EpisodeStats episode_stats() const { return episode_stats_of(env_); }
  E& inner() { return env_; }
  const E& inner() const { return env_; }

 private:
  E env_;
  EnvSpec spec_;
  Rng ties_{0x7135};
};

}  // namespace hympo
