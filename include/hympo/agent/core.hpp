/// @file core.hpp
/// `AgentCore<Env>`: the state of an agent, in one place, shared by the two training loops
/// (single_loop.hpp, threaded_loop.hpp), the checkpoint code (checkpoint.hpp) and the `Agent`
/// front (agent.hpp). Everything here is what a checkpoint holds, plus workspaces.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <new>
#include <string>

#include "hympo/agent/actor.hpp"
#include "hympo/agent/config.hpp"
#include "hympo/agent/options.hpp"
#include "hympo/agent/train_result.hpp"
#include "hympo/core/error.hpp"
#include "hympo/core/rng.hpp"
#include "hympo/env/env.hpp"
#include "hympo/mpo/learner.hpp"
#include "hympo/replay/replay.hpp"
#include "hympo/spaces/normalizer.hpp"

namespace hympo {

template <class Env>
struct AgentCore {
  using Space = typename Env::action_space;
  using S = Scalar;

  AgentCore(const EnvSpec& spec_, const AgentConfig& cfg_, std::uint64_t seed)
      : cfg(cfg_),
        spec(spec_),
        learner(spec_, cfg_.mpo, cfg_.policy, cfg_.critic, seed),
        actor(spec_, cfg_.policy, seed),
        act_policy(spec_.observation_dims, cfg_.policy),
        replay(make_replay(spec_, cfg_)),
        limiter(cfg_.replay.max_transition_use, std::max<std::int64_t>(cfg_.warmup_steps, 1)),
        eval_rng(seed, 0xe7),
        sample_rng(seed, 0x5a),
        norm(spec_.observation_dims, cfg_.normalization_clip),
        act_norm(spec_.observation_dims, cfg_.normalization_clip) {
    actor.policy().params().copy_values_from(learner.policy().params());
    act_policy.params().copy_values_from(learner.policy().params());
    act_policy.set_training(false);
    obs.resize(spec_.observation_dims, 1);
  }

  bool normalizing() const { return cfg.normalize_observations; }
  /// Normalises a replayed batch with the current statistics (when normalising).
  void normalize_batch() {
    if (normalizing()) norm.apply(batch.observations);
  }

  /// Transitions used by one learner step (the limiter's unit).
  std::int64_t per_step() const { return static_cast<std::int64_t>(cfg.batch_size * cfg.replay.sequence_length); }

  /// The replay, or a ConfigError that names the field and the bytes it asked for.
  static SequenceReplay<Space, S> make_replay(const EnvSpec& spec, const AgentConfig& cfg) {
    const double bytes = static_cast<double>(cfg.replay.capacity) *
                         static_cast<double>(SequenceReplay<Space, S>::bytes_per_slot(spec.observation_dims));
    try {
      return SequenceReplay<Space, S>(spec.observation_dims, cfg.replay.capacity, cfg.replay.sequence_length);
    } catch (const std::bad_alloc&) {
      throw ConfigError("AgentConfig.replay.capacity = " + std::to_string(cfg.replay.capacity) + " needs " +
                        std::to_string(bytes / 1e9) + " GB for " + std::to_string(spec.observation_dims) +
                        "-dimensional observations; the allocation failed");
    }
  }

  AgentConfig cfg;
  TrainOptions options;
  EnvSpec spec;
  mpo::Learner<Space, S> learner;
  Actor<Env> actor;
  PolicyNetwork<Space, S> act_policy;  ///< act() and evaluate()
  SequenceReplay<Space, S> replay;
  RateLimiter limiter;
  Rng eval_rng, sample_rng;
  RunState run;
  /// Observation statistics: `norm` is updated by the acting stream (the actor's thread in
  /// threaded mode, under the loop's lock) and used for acting and for learner batches;
  /// `act_norm` is its copy for act() and evaluate(), refreshed by the loops' own thread.
  ObservationNormalizer norm, act_norm;
  SequenceBatch<Space, S> batch;
  MatrixXT<S> obs;
  HybridDistribution<Space, S> act_dist;
  ActionBatch<Space, S> act_batch;
};

}  // namespace hympo
