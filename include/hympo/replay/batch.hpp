/// @file batch.hpp
/// `SequenceBatch<Space>`: what SequenceReplay::sample fills and Learner::step consumes.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "hympo/core/types.hpp"
#include "hympo/spaces/action.hpp"
#include "hympo/spaces/concepts.hpp"

namespace hympo {

/// B sequences of T transitions in time-major layout: observation column t*B + b for
/// t = 0..T (T+1 observations), every other column t*B + b for t = 0..T-1. `mask` is 1 for a
/// real transition and 0 for padding past an episode's end (resize() sets it to 1: a batch
/// filled by hand is all real).
template <ActionSpace Space, class S = Scalar>
struct SequenceBatch {
  Index batch = 0, length = 0;
  MatrixXT<S> observations;            ///< obs_dims x B(T+1)
  ActionBatch<Space, S> actions;       ///< B*T
  RowVectorXT<S> rewards;              ///< B*T
  RowVectorXT<S> discounts;            ///< B*T
  RowVectorXT<S> behaviour_log_probs;  ///< B*T
  RowVectorXT<S> mask;                 ///< B*T: 1 real, 0 padding
  /// Optional per-state masks of the categorical choices (logits x B(T+1), the observations'
  /// columns; empty: every choice valid). The learner masks the target and the online policy
  /// with them, so the E-step, the M-step and Retrace see the valid choices only.
  ActionMask action_masks;

  void resize(Index obs_dims, Index b, Index t) {
    batch = b;
    length = t;
    observations.resize(obs_dims, b * (t + 1));
    actions.resize(b * t);
    rewards.resize(b * t);
    discounts.resize(b * t);
    behaviour_log_probs.resize(b * t);
    mask.setOnes(b * t);
  }
  /// Real transitions in the batch (the sum of the mask).
  Index real_transitions() const {
    Index n = 0;
    for (Index c = 0; c < mask.size(); ++c) n += mask(c) != S(0) ? 1 : 0;
    return n;
  }
};

}  // namespace hympo
