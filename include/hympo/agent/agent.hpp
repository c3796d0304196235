/// @file agent.hpp
/// `Agent<Env>`: the user's entry point (docs/design.md section 8). It owns a Learner, a replay and the
/// acting policy (core.hpp), and trains on any type satisfying `hympo::Environment`:
///
///   hympo::Agent<MyEnv> agent(env.spec(), hympo::AgentConfig::small(), /*seed=*/1);
///   hympo::TrainResult r = agent.train(env, 20000);     // + optional callbacks
///   double mean_return = agent.evaluate(env, 10);       // policy mode: mean / argmax
///   hympo::Action<MyEnv::action_space> a = agent.act(observation);
///
/// AgentConfig is what is learned (and checkpointed); TrainOptions (options.hpp) is how a run
/// is driven: periodic evaluation, the progress line, the CSV curve, threads, checkpoints.
/// Callbacks (callbacks.hpp) are trailing arguments of train().
///
/// Modes: single thread (default; the same seed and binary give bit-identical results, and a
/// run resumed from a checkpoint continues exactly: single_loop.hpp) or, with
/// TrainOptions::threaded, an actor thread stepping the environment while the calling thread
/// learns (threaded_loop.hpp).
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <cstdint>
#include <new>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <type_traits>
#include <utility>

#include "hympo/agent/callbacks.hpp"
#include "hympo/agent/checkpoint.hpp"
#include "hympo/agent/config.hpp"
#include "hympo/agent/core.hpp"
#include "hympo/agent/evaluate.hpp"
#include "hympo/agent/loop.hpp"
#include "hympo/agent/options.hpp"
#include "hympo/agent/single_loop.hpp"
#include "hympo/agent/threaded_loop.hpp"
#include "hympo/agent/train_result.hpp"
#include "hympo/core/error.hpp"
#include "hympo/core/file.hpp"
#include "hympo/env/env.hpp"
#include "hympo/io/policy.hpp"

namespace hympo {

template <class Env>
class Agent {
  static_assert(check_environment<Env>());

 public:
  using env_type = Env;
  using action_space = typename Env::action_space;
  using Space = action_space;
  using S = Scalar;

  /// The environment's suggested categorical prior (EnvSpec::initial_probs, e.g. ActOrRepeat's
  /// 95% repeat) is used when cfg.policy.initial_probs is empty.
  Agent(const EnvSpec& spec, const AgentConfig& cfg, std::uint64_t seed, const TrainOptions& options = {}) try
      : c_(spec, with_spec_prior((cfg.validate(), cfg), spec), seed) {
    set_options(options);
  } catch (const std::bad_alloc&) {
    throw ConfigError("Agent: the allocation failed; this configuration needs " +
                      estimate_memory<Space>(spec, cfg).describe());
  }

  /// How the next train() calls run (validated; throws ConfigError naming the field).
  void set_options(const TrainOptions& o) {
    o.validate();
    c_.options = o;
  }
  const TrainOptions& options() const { return c_.options; }

  /// Trains for `env_steps` environment steps; periodic evaluations (TrainOptions::eval_every)
  /// run on a copy of `env`.
  template <class... Callbacks>
  TrainResult train(Env& env, std::int64_t env_steps, Callbacks&&... callbacks) {
    if constexpr (std::is_copy_constructible_v<Env>) {
      if (c_.options.eval_every > 0) {
        Env eval_env = env;
        return train_impl(env, &eval_env, env_steps, callbacks...);
      }
    } else {
      if (c_.options.eval_every > 0)
        throw ConfigError("TrainOptions.eval_every > 0 needs a copyable environment or train(env, eval_env, steps)");
    }
    return train_impl(env, nullptr, env_steps, callbacks...);
  }

  /// As above, evaluating on `eval_env`.
  template <class... Callbacks>
  TrainResult train(Env& env, Env& eval_env, std::int64_t env_steps, Callbacks&&... callbacks) {
    // One object for both: an evaluation would reset the training episode mid-way (and in
    // threaded mode two threads would step it).
    if (&env == &eval_env)
      throw ConfigError("Agent::train: eval_env is the training environment itself; pass a second environment object");
    return train_impl(env, &eval_env, env_steps, callbacks...);
  }

  /// Mean return over `episodes` episodes with the policy mode (mean / argmax) of the latest
  /// policy; uses its own random stream, so it does not change training.
  double evaluate(Env& env, int episodes) {
    check_same_spec(c_.spec, env.spec(), "Agent::evaluate: the environment");
    return evaluate_policy(c_, env, episodes);
  }

  /// The policy mode at one observation, clipped to the bounds; allocation-free. A NaN or
  /// infinite observation entry raises EnvironmentError, a non-finite action NumericalError.
  template <class Obs>
  Action<Space, S> act(const Obs& observation) {
    return act_mode(c_, observation);
  }
  /// The mode among the choices `mask` allows (one entry per logit: every categorical
  /// dimension's choices in order, 1 valid, 0 invalid); errors as PolicyRunner::act(obs, mask).
  template <class Obs, class Mask>
  Action<Space, S> act(const Obs& observation, const Mask& mask) {
    return act_mode(c_, observation, mask);
  }

  Learner<Space, S>& learner() { return c_.learner; }
  const Learner<Space, S>& learner() const { return c_.learner; }
  const SequenceReplay<Space, S>& replay() const { return c_.replay; }
  const AgentConfig& config() const { return c_.cfg; }
  const EnvSpec& spec() const { return c_.spec; }
  /// Env steps and episodes of all train() calls of this agent (and of the run it was loaded from).
  std::int64_t total_env_steps() const { return c_.run.env_steps; }
  std::int64_t total_episodes() const { return c_.run.episodes; }
  /// Mean return of the agent's last 10 training episodes (NaN before the first).
  double train_return() const { return c_.run.train_return(); }
  /// True between episodes, where a checkpoint resumes exactly (train() resets lazily).
  bool between_episodes() const { return c_.actor.between_episodes(); }
  /// The agent's whole state (core.hpp), for training loops outside this class: the learner
  /// rank of hympo::dist runs on it, and saves it as an ordinary checkpoint.
  AgentCore<Env>& core() { return c_; }
  const AgentCore<Env>& core() const { return c_; }

  /// Writes everything needed to resume exactly (checkpoint.hpp). Atomic: on failure IoError
  /// is thrown and an existing file at `path` is left as it was. Resuming is exact for a
  /// checkpoint written between episodes (between_episodes(); a checkpoint_every save always
  /// is): save, load, train(M) gives the same updates, returns and evaluations as the
  /// uninterrupted run, single-thread. From a callback of a threaded train() it first parks
  /// the actor thread at a step boundary (threaded_loop.hpp), so the file is a state at rest.
  /// Not to be called from another thread while train() runs.
  void save(const std::string& path) const {
    const ParkedActor parked(c_.park);
    save_checkpoint(c_, path);
  }

  /// Writes the latest policy for deployment with PolicyRunner<Space> (io/policy.hpp): the
  /// network, the environment's spec and, when normalising observations, the normalizer
  /// (frozen at its current statistics). Atomic; throws IoError.
  void export_policy(const std::string& path) const {
    io::save_policy(path, c_.learner.policy(), c_.spec, c_.normalizing() ? &c_.act_norm : nullptr);
  }

  /// An agent restored from a checkpoint of save(), with `options` for its next train()
  /// calls. Throws CheckpointError when the file is truncated, corrupt, of another format
  /// version, for another action space or scalar type, and IoError when it cannot be read.
  static Agent load(const std::string& path, const TrainOptions& options = {}) {
    return load_bytes(io::read_file(path), path, options);
  }
  /// As load(), from the file's bytes (`name` is used in error messages).
  static Agent load_bytes(std::string_view bytes, const std::string& name, const TrainOptions& options = {}) {
    Agent a(load_checkpoint<Env>(bytes, name));
    a.set_options(options);
    return a;
  }

 private:
  explicit Agent(AgentCore<Env>&& core) : c_(std::move(core)) {}

  static AgentConfig with_spec_prior(AgentConfig cfg, const EnvSpec& spec) {
    if (cfg.policy.initial_probs.empty() && !spec.initial_probs.empty()) {
      // Rows the spec leaves out are uniform; rows beyond the space's are an error.
      cfg.policy.initial_probs = spec.initial_probs;
      const auto shape = space_shape<Space>(spec);
      if (cfg.policy.initial_probs.size() < static_cast<std::size_t>(shape.discrete()))
        cfg.policy.initial_probs.resize(static_cast<std::size_t>(shape.discrete()));
      PolicyNetwork<Space, S>::check_initial_probs(cfg.policy.initial_probs, spec.name + ": EnvSpec.initial_probs",
                                                   shape);
    }
    return cfg;
  }

  template <class... C>
  TrainResult train_impl(Env& env, Env* eval_env, std::int64_t env_steps, C&... cbs) {
    if (env_steps < 0) throw ConfigError("Agent::train: env_steps = " + std::to_string(env_steps) + "; allowed >= 0");
    check_same_spec(c_.spec, env.spec(), "Agent::train: the environment");
    if (eval_env) check_same_spec(c_.spec, eval_env->spec(), "Agent::train: the evaluation environment");
    const TrainOptions& o = c_.options;
    // Automatic: up to every core in threaded mode too. The actor thread waits on the rate
    // limiter most of the time (an env step per update), and idle pool threads yield the core:
    // the threaded pendulum ran 1534-1560 updates/s with 2 learner threads on 2 cores, against
    // 1174-1292 when the actor kept a core of its own (docs/benchmarks.md, issue 20).
    c_.learner.set_threads(o.learner_threads, 0);
    std::optional<ProgressLine> progress;
    std::optional<CsvCurve> csv;
    if (o.progress_seconds > 0) progress.emplace(o.progress_seconds);
    if (!o.csv_path.empty()) csv.emplace(o.csv_path, /*append=*/c_.run.env_steps > 0);
    TrainResult r;
    LoopContext<Env> loop(c_, eval_env, env_steps, r);
    OptionalCallback<ProgressLine> pl{progress ? &*progress : nullptr};
    OptionalCallback<CsvCurve> cc{csv ? &*csv : nullptr};
    HookSet<OptionalCallback<ProgressLine>, OptionalCallback<CsvCurve>, C...> hooks(pl, cc, cbs...);
    try {
      if (o.threaded)
        train_threaded(c_, env, loop, r, hooks);
      else
        train_single(c_, env, loop, r, hooks);
    } catch (const std::bad_alloc&) {
      throw ConfigError("Agent::train: an allocation failed; this configuration needs " +
                        estimate_memory<Space>(c_.spec, c_.cfg).describe());
    }
    loop.finish(hooks);
    return r;
  }

  AgentCore<Env> c_;
};

}  // namespace hympo
