/// @file single_loop.hpp
/// The single-thread training loop: act, store, learn, evaluate, checkpoint, in that order,
/// one env step at a time. The same seed and binary give bit-identical results, and a run
/// resumed from one of its checkpoints continues exactly as the uninterrupted run does.
///
/// Updates: after warm-up each env step adds updates_per_step to a budget (capped at
/// updates_per_step + 1) that learner steps spend, while the replay holds a sequence and the
/// rate limiter (max_transition_use) allows.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <cstdint>

#include "hympo/agent/core.hpp"
#include "hympo/agent/loop.hpp"

namespace hympo {

namespace detail {
/// Replay writes of the single-thread loop: straight into the replay and the limiter.
template <class Env>
struct DirectSink {
  AgentCore<Env>& a;
  template <class Obs>
  void begin_episode(const Obs& o, const ChoiceMask& mask) {
    a.replay.begin_episode(o, mask);
    observe(o);
  }
  template <class Act, class Obs>
  void add(const Act& act, double reward, double discount, double logp, const Obs& o, const ChoiceMask& mask) {
    a.replay.add(act, reward, discount, logp, o, mask);
    a.limiter.inserted();
    observe(o);
  }
  void end_episode() { a.replay.end_episode(); }
  /// The acting policy's input, normalised with the current statistics.
  template <class M>
  void normalize(M& obs) const {
    if (a.normalizing()) a.norm.apply(obs);
  }

 private:
  template <class Obs>
  void observe(const Obs& o) {
    if (!a.normalizing()) return;
    a.norm.update(o);
    a.refresh_eval_statistics();
  }
};
}  // namespace detail

template <class Env>
void train_single(AgentCore<Env>& a, Env& env, LoopContext<Env>& loop, TrainResult& r, Hooks& hooks) {
  detail::DirectSink<Env> sink{a};
  a.actor.abandon_episode(sink);
  const bool verbose = a.options.progress_seconds > 0;
  const double ups = a.cfg.updates_per_step;
  bool stop = false;
  while (!loop.done() && !stop) {
    const auto out = a.actor.step(env, sink, a.run.env_steps, verbose);
    r.aborted_episodes = a.actor.aborts().total;
    r.last_abort = a.actor.aborts().last;
    if (!out.stepped) continue;
    if (out.episode_ended) stop = loop.episode_ended(out.episode, hooks) || stop;
    if (a.run.env_steps >= a.cfg.warmup_steps) {
      a.run.budget = std::min(a.run.budget + ups, ups + 1.0);
      while (a.run.budget >= 1.0 && !stop && a.replay.sequences() > 0 && a.limiter.can_sample(a.per_step())) {
        a.replay.sample(a.sample_rng, a.cfg.batch_size, a.batch);
        a.normalize_batch();
        a.limiter.sampled(a.per_step());
        stop = loop.learn(hooks) || stop;
        a.run.budget -= 1.0;
        if (a.behaviour_due()) a.refresh_behaviour();
      }
      if (a.run.budget >= 1.0 && !stop && a.replay.sequences() > 0) ++r.rate_limited;  // the limiter held
    }
    stop = loop.maybe_evaluate(a.run.env_steps, hooks) || stop;
    if (a.actor.between_episodes() && loop.checkpoint_due(a.run.env_steps)) loop.checkpoint(a.run.env_steps);
    stop = hooks.status(loop.status(a.run.env_steps)) || stop;
  }
  r.stopped_by_callback = stop;
}

}  // namespace hympo
