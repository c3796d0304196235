/// @file argmax_relax.hpp
/// `ArgmaxRelax<E>`: the paper's "argmax-MPO" baseline. Each categorical dim of E with K
/// choices becomes K continuous weights in [-1, 1]; E receives the index of the largest weight
/// (ties: the lowest index). E's continuous dims are kept first. The agent's space is purely
/// continuous, so plain continuous MPO trains it.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <string>
#include <utility>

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
  TimeStep reset(Rng& rng) { return env_.reset(rng); }
  TimeStep step(const Action<action_space>& a) { return env_.step(to_inner(a)); }

  Action<Inner> to_inner(const Action<action_space>& a) const {
    Action<Inner> out;
    for (int i = 0; i < Dc; ++i) out.continuous(i) = a.continuous(i);
    for (std::size_t j = 0; j < static_cast<std::size_t>(Ddi); ++j) {
      const int off = Dc + logits_offsets<Inner>[j];
      int best = 0;
      for (int q = 1; q < Inner::choices[j]; ++q)
        if (a.continuous(off + q) > a.continuous(off + best)) best = q;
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
};

}  // namespace hympo
