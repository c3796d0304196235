/// @file synthetic.hpp
/// A synthetic learner batch for benchmarks and tests of the learner step: observations
/// ~ N(0, 1), continuous actions uniform in the bounds, discrete actions uniform over their
/// choices, rewards ~ U(0, 1), discounts 1, behaviour log-probs -1. Deterministic in `seed`.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include "hympo/core/rng.hpp"
#include "hympo/core/types.hpp"
#include "hympo/replay/replay.hpp"
#include "hympo/spaces/spec.hpp"

namespace hympo::mpo {

template <ActionSpace Space, class S = Scalar>
void fill_synthetic_batch(const SpaceSpec& spec, Index batch, Index length, std::uint64_t seed,
                          SequenceBatch<Space, S>& out) {
  const auto shape = space_shape<Space>(spec);
  if constexpr (is_dynamic_space<Space>) out.actions.set_shape(shape);
  out.resize(spec.observation_dims, batch, length);
  Rng rng(seed);
  for (Index i = 0; i < out.observations.size(); ++i) out.observations.data()[i] = static_cast<S>(rng.normal());
  for (Index c = 0; c < out.actions.cols(); ++c) {
    for (int d = 0; d < shape.continuous(); ++d)
      out.actions.continuous(d, c) = static_cast<S>(rng.uniform(spec.action_low(d), spec.action_high(d)));
    for (int d = 0; d < shape.discrete(); ++d)
      out.actions.discrete(d, c) =
          static_cast<int>(rng.uniform_int(static_cast<std::uint64_t>(shape.choices(static_cast<std::size_t>(d)))));
    out.rewards(c) = static_cast<S>(rng.uniform());
    out.discounts(c) = S(1);
    out.behaviour_log_probs(c) = S(-1);
  }
}

}  // namespace hympo::mpo
