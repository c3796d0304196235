/// @file core.hpp
/// `AgentCore<Env>`: the state of an agent, in one place, shared by the two training loops
/// (single_loop.hpp, threaded_loop.hpp), the checkpoint code (checkpoint.hpp) and the `Agent`
/// front (agent.hpp). Everything here is what a checkpoint holds, plus workspaces.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <cstdio>
#include <new>
#include <string>
#include <vector>

#if defined(__unix__) || defined(__APPLE__)
#include <unistd.h>
#endif

#include "hympo/agent/actor.hpp"
#include "hympo/agent/config.hpp"
#include "hympo/agent/options.hpp"
#include "hympo/agent/train_result.hpp"
#include "hympo/core/error.hpp"
#include "hympo/core/file.hpp"
#include "hympo/core/rng.hpp"
#include "hympo/env/env.hpp"
#include "hympo/mpo/learner.hpp"
#include "hympo/replay/replay.hpp"
#include "hympo/spaces/normalizer.hpp"

namespace hympo {

/// The memory an agent takes: its replay (exact), and a rough upper estimate for its networks
/// and learner step, so that a configuration (or a checkpoint's) far beyond the machine is
/// refused with the figures instead of a bare std::bad_alloc after many GB were taken.
struct MemoryEstimate {
  static std::string gb(double bytes) {
    char s[32];
    std::snprintf(s, sizeof s, "%.3g GB", bytes / 1e9);
    return s;
  }
  double parameter_bytes = 0;  ///< every copy of both networks (values, gradients, Adam, targets, actors)
  double workspace_bytes = 0;  ///< the learner step's activations and gradients
  double replay_bytes = 0;     ///< replay.capacity slots
  double total() const { return parameter_bytes + workspace_bytes + replay_bytes; }
  /// "about X GB: Y GB of parameters (policy.hidden, critic.hidden), Z GB of learner
  /// workspace (batch_size x sequence_length x (mpo.action_samples + 1) rows)".
  std::string describe() const {
    return "about " + gb(total()) + ": " + gb(parameter_bytes) +
           " of network parameters (policy.hidden, critic.hidden, in 12 copies) and " + gb(workspace_bytes) +
           " of learner workspace (batch_size x sequence_length x (mpo.action_samples + 1) rows by the layer widths) "
           "and " +
           gb(replay_bytes) + " of replay (replay.capacity)";
  }
};

template <class Space>
MemoryEstimate estimate_memory(const EnvSpec& spec, const AgentConfig& cfg) {
  auto widths = [](const std::vector<Index>& hidden) {
    double w = 0;
    for (Index h : hidden) w += static_cast<double>(h);
    return w;
  };
  const auto shape = space_shape<Space>(spec);
  const double obs = static_cast<double>(spec.observation_dims);
  const double dc = shape.continuous(), l = shape.logits();
  const auto [policy, critic] = io::network_weights(obs, dc, l, cfg.policy.hidden, cfg.critic.hidden);
  const double bt = static_cast<double>(cfg.batch_size) * static_cast<double>(cfg.replay.sequence_length);
  const double rows = bt * (static_cast<double>(cfg.mpo.action_samples) + 1);
  MemoryEstimate m;
  m.parameter_bytes = sizeof(Scalar) * 12.0 * (policy + critic);
  // Three values per row and unit: the critic on every sampled action, the online and target
  // policies on every state. Measured: batch 512, sequence 6, 20 samples, 500-500-500 networks
  // peaked at 1.05 GB resident (hympo_learner_bench); this gives 1.3 GB.
  m.workspace_bytes = sizeof(Scalar) * 3.0 * (rows * widths(cfg.critic.hidden) + 2 * bt * widths(cfg.policy.hidden));
  m.replay_bytes = static_cast<double>(cfg.replay.capacity) *
                   static_cast<double>(SequenceReplay<Space, Scalar>::bytes_per_slot(spec.observation_dims, shape));
  return m;
}

/// The machine's physical memory in bytes (0 when unknown).
inline double physical_memory_bytes() {
#if defined(__unix__) || defined(__APPLE__)
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0) return static_cast<double>(pages) * static_cast<double>(page);
#endif
  return 0;
}

/// How Agent::save() reaches a running threaded loop: while `park` is set (by
/// train_threaded, for the duration of the call), park(ctx, true) stops the actor thread at
/// a step boundary and returns once it is still, and park(ctx, false) lets it go on. A save
/// from a callback then reads the replay, the random states and the policies at rest.
struct ActorPark {
  void* ctx = nullptr;
  void (*park)(void*, bool) = nullptr;
};

/// Parks the actor for its lifetime (nothing when no threaded loop runs).
class ParkedActor {
 public:
  explicit ParkedActor(const ActorPark& p) : p_(p) {
    if (p_.park) p_.park(p_.ctx, true);
  }
  ~ParkedActor() {
    if (p_.park) p_.park(p_.ctx, false);
  }
  ParkedActor(const ParkedActor&) = delete;
  ParkedActor& operator=(const ParkedActor&) = delete;

 private:
  ActorPark p_;
};

template <class Env>
struct AgentCore {
  using Space = typename Env::action_space;
  using S = Scalar;

  AgentCore(const EnvSpec& spec_, const AgentConfig& cfg_, std::uint64_t seed)
      : cfg(fits_memory(spec_, cfg_)),
        spec(spec_),
        learner(spec_, cfg_.mpo, cfg_.policy, cfg_.critic, seed),
        actor(spec_, cfg_.policy, seed, uniform_exploration_of(cfg_)),
        act_policy(learner.shape(), spec_.observation_dims, cfg_.policy),
        replay(make_replay(spec_, cfg_)),
        limiter(cfg_.replay.max_transition_use, std::max<std::int64_t>(cfg_.warmup_steps, 1)),
        eval_rng(seed, 0xe7),
        sample_rng(seed, 0x5a),
        norm(spec_.observation_dims, cfg_.normalization_clip),
        act_norm(spec_.observation_dims, cfg_.normalization_clip) {
    act_dist.set_shape(learner.shape());
    act_batch.set_shape(learner.shape());
    batch.actions.set_shape(learner.shape());
    refresh_behaviour();
    refresh_eval_policy();
    act_policy.set_training(false);
    obs.resize(spec_.observation_dims, 1);
  }

  bool normalizing() const { return cfg.normalize_observations; }

  // The copies of the learner's policy, and the one rule that keeps them; every loop (single,
  // threaded, MPI) and the checkpoint loader call these and nothing else:
  // - the behaviour copy, actor.policy(), acts in the training episodes. It takes the learner's
  //   parameters at the start and after every learner step that behaviour_due() names (every
  //   actor_update_period-th); in threaded mode through the loop's snapshot, which the actor
  //   thread adopts under the lock, and over MPI through a published message.
  // - the evaluation copy, act_policy with act_norm, serves act(), evaluate() and saved
  //   policies. Its parameters follow the learner's at every evaluation and at the end of each
  //   train() call (refresh_eval_policy, on the learner's thread); its statistics follow `norm`
  //   whenever the acting stream changed them, on the thread that holds `norm` (the single
  //   loop after each observation, the threaded and MPI learners under their lock, once per
  //   iteration) and after a load (refresh_eval_statistics).
  bool behaviour_due() const { return learner.steps() % cfg.actor_update_period == 0; }
  void refresh_behaviour() { actor.policy().params().copy_values_from(learner.policy().params()); }
  void refresh_eval_policy() { act_policy.params().copy_values_from(learner.policy().params()); }
  void refresh_eval_statistics() {
    if (normalizing()) act_norm.copy_from(norm);
  }
  /// Normalises a replayed batch with the current statistics (when normalising).
  void normalize_batch() {
    if (normalizing()) norm.apply(batch.observations);
  }

  /// `cfg`, or a ConfigError when its replay, networks and learner step would need more than
  /// the machine's physical memory (estimate_memory).
  static const AgentConfig& fits_memory(const EnvSpec& spec, const AgentConfig& cfg) {
    const MemoryEstimate m = estimate_memory<Space>(spec, cfg);
    const double have = physical_memory_bytes();
    if (have > 0 && m.total() > have)
      throw ConfigError("AgentConfig: this configuration needs " + m.describe() + "; this machine has " +
                        MemoryEstimate::gb(have));
    return cfg;
  }

  /// Transitions used by one learner step (the limiter's unit).
  std::int64_t per_step() const { return static_cast<std::int64_t>(cfg.batch_size * cfg.replay.sequence_length); }

  /// The replay, or a ConfigError that names the field and the bytes it asked for.
  static SequenceReplay<Space, S> make_replay(const EnvSpec& spec, const AgentConfig& cfg) {
    const auto shape = space_shape<Space>(spec);
    const double bytes = static_cast<double>(cfg.replay.capacity) *
                         static_cast<double>(SequenceReplay<Space, S>::bytes_per_slot(spec.observation_dims, shape));
    try {
      return SequenceReplay<Space, S>(shape, spec.observation_dims, cfg.replay.capacity, cfg.replay.sequence_length);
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
  /// `act_norm` is its copy for act() and evaluate() (refresh_eval_statistics).
  ObservationNormalizer norm, act_norm;
  SequenceBatch<Space, S> batch;
  MatrixXT<S> obs;
  HybridDistribution<Space, S> act_dist;
  ActionBatch<Space, S> act_batch;
  /// Set while a threaded train() runs; not part of the state.
  ActorPark park;
};

}  // namespace hympo
