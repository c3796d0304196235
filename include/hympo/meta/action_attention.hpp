/// @file action_attention.hpp
/// `ActionAttention<E>`: the paper's action-attention meta action (section 4.2) for a purely
/// continuous E with n >= 2 actuators. The agent chooses one actuator (Categorical<n>) and one
/// value in [-1, 1] (Continuous<1>); E receives that value mapped linearly to the chosen
/// actuator's range and zero (clipped to the range) on every other actuator.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>

#include "hympo/env/env.hpp"
#include "hympo/meta/common.hpp"

namespace hympo {

template <Environment E>
class ActionAttention {
  using Inner = typename E::action_space;
  static constexpr int N = Inner::continuous_dims;
  static_assert(Inner::discrete_dims == 0,
                "hympo::ActionAttention<E>: E must be purely continuous (its action space has discrete dims)");
  static_assert(N >= 2, "hympo::ActionAttention<E>: E needs at least 2 continuous dims to choose among");

 public:
  using action_space = HybridSpace<Continuous<1>, Categorical<N>>;
  using inner_type = E;

  explicit ActionAttention(E env) : env_(std::move(env)) {
    inner_spec_ = env_.spec();
    spec_ = inner_spec_;
    spec_.name = "ActionAttention(" + inner_spec_.name + ")";
    spec_.action_low = VectorX::Constant(1, -1);
    spec_.action_high = VectorX::Constant(1, 1);
    spec_.initial_probs = {};
  }
  ActionAttention() requires std::default_initializable<E> : ActionAttention(E{}) {}

  EnvSpec spec() const { return spec_; }
  TimeStep reset(Rng& rng) {
    counter_.new_episode();
    return env_.reset(rng);
  }
  TimeStep step(const Action<action_space>& a) { return env_.step(to_inner(a)); }

  Action<Inner> to_inner(const Action<action_space>& a) {
    const int k = a.discrete[0];
    if (k < 0 || k >= N)
      throw EnvironmentError(spec_.name + ": chosen actuator " + std::to_string(k) + " outside [0, " +
                             std::to_string(N) + ")");
    Action<Inner> out;
    clip_to_bounds(inner_spec_, out);  // zero, or the bound nearest zero
    const double v = std::min(std::max(static_cast<double>(a.continuous(0)), -1.0), 1.0);
    out.continuous(k) = static_cast<Scalar>(inner_spec_.action_low(k) +
                                            (v + 1.0) * 0.5 * (inner_spec_.action_high(k) - inner_spec_.action_low(k)));
    counter_.count(k);
    return out;
  }

  /// use_<i>: fraction of this episode's steps that drove actuator i.
  EpisodeStats episode_stats() const {
    EpisodeStats s = counter_.fractions("use_");
    for (auto& kv : episode_stats_of(env_)) s.push_back(std::move(kv));
    return s;
  }

  E& inner() { return env_; }
  const E& inner() const { return env_; }

 private:
  E env_;
  EnvSpec inner_spec_, spec_;
  ChoiceCounter<N> counter_;
};

}  // namespace hympo
