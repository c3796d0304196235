/// @file loop.hpp
/// What both training loops share around the acting step (actor.hpp): the call's counters and
/// clock, the RunStatus the callbacks see, episode ends, periodic evaluations at absolute
/// multiples of eval_every, periodic checkpoints at the first episode end at or after each
/// multiple of checkpoint_every, and the learner step with its acting-policy refresh.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "hympo/agent/callbacks.hpp"
#include "hympo/agent/checkpoint.hpp"
#include "hympo/agent/core.hpp"
#include "hympo/agent/evaluate.hpp"
#include "hympo/agent/train_result.hpp"

namespace hympo {

template <class Env>
class LoopContext {
 public:
  using Clock = std::chrono::steady_clock;

  LoopContext(AgentCore<Env>& a, Env* eval_env, std::int64_t target, TrainResult& r)
      : a_(a), eval_env_(eval_env), target_(target), r_(r), env0_(a.run.env_steps), learner0_(a.learner.steps()) {
    const auto& o = a.options;
    next_eval_ = o.eval_every > 0 ? (a.run.env_steps / o.eval_every + 1) * o.eval_every : 0;
    next_checkpoint_ = o.checkpoint_every > 0 ? (a.run.env_steps / o.checkpoint_every + 1) * o.checkpoint_every : 0;
  }

  double wall() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  std::int64_t call_steps() const { return a_.run.env_steps - env0_; }
  std::int64_t target() const { return target_; }
  /// The agent's env and learner steps when this train() call started.
  std::int64_t start_env_steps() const { return env0_; }
  std::int64_t start_learner_steps() const { return learner0_; }
  bool done() const { return call_steps() >= target_; }

  /// The status at `env_steps` (the actor's count, which in threaded mode runs ahead of the
  /// agent's own run state until the loop joins).
  RunStatus status(std::int64_t env_steps) const {
    RunStatus s;
    s.env_steps = env_steps;
    s.call_env_steps = env_steps - env0_;
    s.call_target = target_;
    s.learner_steps = a_.learner.steps();
    s.call_learner_steps = a_.learner.steps() - learner0_;
    s.episodes = a_.run.episodes;
    s.wall_s = wall();
    s.train_return = a_.run.train_return();
    s.eval_return = a_.run.eval_return;
    s.last_stats = r_.last_stats;
    s.rate_limited = r_.rate_limited;
    return s;
  }

  bool episode_ended(EpisodeInfo e, Hooks& hooks) {
    a_.run.add_episode(e.episode_return);
    e.episode = a_.run.episodes;
    ++r_.episodes;
    return hooks.episode(e);
  }

  /// One learner step on a batch already sampled into a.batch.
  bool learn(Hooks& hooks) {
    r_.last_stats = a_.learner.step(a_.batch);
    return hooks.update(r_.last_stats);
  }

  /// Evaluates when `env_steps` reached the next multiple of eval_every (at most once per
  /// call of this function: a threaded actor that ran past two multiples is evaluated once).
  bool maybe_evaluate(std::int64_t env_steps, Hooks& hooks) {
    if (next_eval_ == 0 || env_steps < next_eval_ || !eval_env_) return false;
    const auto every = a_.options.eval_every;
    next_eval_ = (env_steps / every + 1) * every;
    hooks.status(status(env_steps));
    EvalInfo e;
    e.env_steps = env_steps;
    e.learner_steps = a_.learner.steps();
    e.mean_return = evaluate_policy(a_, *eval_env_, a_.options.eval_episodes);
    e.wall_s = wall();
    a_.run.eval_return = e.mean_return;
    r_.evals.push_back(e);
    return hooks.eval(e);
  }

  /// True when a checkpoint is due at this episode boundary (`env_steps`: the actor's count).
  bool checkpoint_due(std::int64_t env_steps) const { return next_checkpoint_ > 0 && env_steps >= next_checkpoint_; }
  void checkpoint(std::int64_t env_steps) {
    save_checkpoint(a_, a_.options.checkpoint_path);
    const auto every = a_.options.checkpoint_every;
    next_checkpoint_ = (env_steps / every + 1) * every;
  }

  /// Fills the result at the end of the call.
  void finish(Hooks& hooks) {
    r_.env_steps = call_steps();
    r_.learner_steps = a_.learner.steps();
    r_.total_env_steps = a_.run.env_steps;
    r_.total_episodes = a_.run.episodes;
    r_.train_return = a_.run.train_return();
    r_.eval_return = a_.run.eval_return;
    r_.wall_s = wall();
    hooks.end(status(a_.run.env_steps));
    a_.refresh_eval_policy();
    a_.refresh_eval_statistics();
  }

 private:
  AgentCore<Env>& a_;
  Env* eval_env_;
  std::int64_t target_;
  TrainResult& r_;
  std::int64_t env0_, learner0_;
  std::int64_t next_eval_ = 0, next_checkpoint_ = 0;
  Clock::time_point start_ = Clock::now();
};

}  // namespace hympo
