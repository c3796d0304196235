/// @file threaded_loop.hpp
/// The threaded training loop: an actor thread runs the acting step (actor.hpp) on `env`
/// while the calling thread learns, evaluates, checkpoints and runs every callback. Not
/// bit-reproducible (the interleaving depends on timing); everything else is as in the
/// single-thread loop: step numbers in errors, evaluations at absolute multiples of
/// eval_every (with the actor's env steps at that moment), checkpoints at episode ends.
///
/// Shared state is guarded by one mutex: the replay and limiter (the actor inserts, the
/// learner samples), the actor's step count, finished episodes, the policy snapshot the actor
/// acts with, and a checkpoint request: at an episode end past a checkpoint multiple the actor
/// waits until the learner has written the checkpoint, so the file holds a consistent state.
///
/// A callback may call Agent::save(): the learner then parks the actor at its next step
/// boundary (or finds it waiting at one) and saves a state at rest; the file holds the replay
/// and random states of that step (a mid-episode save, as in the single-thread loop: the
/// episode is abandoned on resume). After an actor exception the learner stops at once: no
/// owed learner step and no callback runs before the exception reaches the caller.
///
/// Pacing (acme's SampleToInsertRatio): updates_per_step learner steps per env step taken in
/// this call after warm-up, as in the single-thread loop. The learner waits when it would get
/// ahead of that ratio; the actor waits when it is more than TrainOptions::actor_lead env
/// steps ahead of the learner, so the acting policy stays close to the learner's, and starts
/// again at half that lead (each side is woken only when the other waits and may go on: a
/// wake-up per learner step cost 17x the context switches). Every exit (the actor finishing or
/// failing, the learner, an evaluation or a callback throwing) stops and joins the actor thread before train() returns
/// or rethrows.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "hympo/agent/core.hpp"
#include "hympo/agent/loop.hpp"

namespace hympo {

namespace detail {
struct Shared {
  std::mutex m;
  std::condition_variable cv;
  std::atomic<bool> stop{false};
  bool actor_done = false, checkpoint_wanted = false;
  bool actor_waiting = false, learner_waiting = false;  // who sleeps on cv (notify only them)
  bool park_wanted = false, actor_still = false;        // a save from a callback (ActorPark)
  std::int64_t steps = 0;                               // the actor's total env steps
  std::vector<EpisodeInfo> finished;                    // handed to the learner thread
  std::int64_t published = 0;                           // policy snapshot version
  std::int64_t learner_steps = 0;                       // the learner's total, published after each step
  std::exception_ptr actor_error;
};

/// Replay writes of the actor thread: under the lock, publishing the step count.
template <class Env>
struct LockedSink {
  AgentCore<Env>& a;
  Shared& sh;
  const std::int64_t& steps;
  template <class Obs>
  void begin_episode(const Obs& o, const ChoiceMask& mask) {
    std::lock_guard<std::mutex> lk(sh.m);
    a.replay.begin_episode(o, mask);
    if (a.normalizing()) a.norm.update(o);
  }
  template <class Act, class Obs>
  void add(const Act& act, double reward, double discount, double logp, const Obs& o, const ChoiceMask& mask) {
    {
      std::lock_guard<std::mutex> lk(sh.m);
      a.replay.add(act, reward, discount, logp, o, mask);
      a.limiter.inserted();
      if (a.normalizing()) a.norm.update(o);
      sh.steps = steps;
      if (!sh.learner_waiting) return;
    }
    sh.cv.notify_all();
  }
  void end_episode() {
    std::lock_guard<std::mutex> lk(sh.m);
    a.replay.end_episode();
  }
  /// On the actor's thread, the only writer of a.norm: no lock needed to read it.
  template <class M>
  void normalize(M& obs) const {
    if (a.normalizing()) a.norm.apply(obs);
  }
};
}  // namespace detail

template <class Env>
void train_threaded(AgentCore<Env>& a, Env& env, LoopContext<Env>& loop, TrainResult& r, Hooks& hooks) {
  detail::Shared sh;
  const std::int64_t env0 = loop.start_env_steps(), learner0 = loop.start_learner_steps(), target = loop.target();
  const std::int64_t e0 = std::max<std::int64_t>(env0, a.cfg.warmup_steps - 1);
  sh.steps = env0;
  sh.learner_steps = learner0;
  const double lead = static_cast<double>(a.options.actor_lead);
  // With the lock held: learner steps owed to the env steps taken (updates_per_step per step
  // after warm-up), and whether the learner can take one now (the replay holds a sequence and
  // the limiter allows). The learner waits while it owes less than one; the actor waits while
  // the learner owes more than `actor_lead` and can pay: it never waits on a learner that
  // cannot learn, so neither side blocks the other for ever.
  auto owed = [&] {
    return a.cfg.updates_per_step * static_cast<double>(sh.steps - e0) -
           static_cast<double>(sh.learner_steps - learner0);
  };
  auto learnable = [&] {
    return sh.steps >= a.cfg.warmup_steps && a.replay.sequences() > 0 && a.limiter.can_sample(a.per_step());
  };
  // The actor stops at `lead` and starts again at half of it: it sleeps through many learner
  // steps instead of waking at every one.
  auto actor_blocked = [&](double limit) { return learnable() && owed() > limit * a.cfg.updates_per_step; };
  auto wake_actor = [&] { return sh.actor_waiting && !actor_blocked(lead / 2); };
  nn::Parameters<Scalar> snapshot = a.learner.policy().params();
  const bool verbose = a.options.progress_seconds > 0;
  // The actor's waits between steps: it is still there (a save may read its state), and it
  // leaves when `go` holds and no save is under way, or when told to stop.
  auto still_wait = [&](std::unique_lock<std::mutex>& lk, auto go) {
    sh.actor_still = true;
    if (sh.park_wanted) sh.cv.notify_all();
    sh.cv.wait(lk, [&] { return sh.stop.load() || (go() && !sh.park_wanted); });
    sh.actor_still = false;
  };
  // Agent::save() from a callback (on this thread): park the actor, then let it go.
  struct Park {
    detail::Shared& sh;
    AgentCore<Env>& a;
    static void call(void* self, bool on) {
      auto& p = *static_cast<Park*>(self);
      std::unique_lock<std::mutex> lk(p.sh.m);
      p.sh.park_wanted = on;
      if (on) {
        p.sh.cv.notify_all();
        p.sh.cv.wait(lk, [&] { return p.sh.actor_still || p.sh.actor_done; });
        p.a.run.env_steps = p.sh.steps;
      } else {
        lk.unlock();
        p.sh.cv.notify_all();
      }
    }
  } park{sh, a};
  a.park = ActorPark{&park, &Park::call};
  struct Unpark {
    AgentCore<Env>& a;
    ~Unpark() { a.park = ActorPark{}; }
  } unpark{a};

  std::thread actor([&] {
    try {
      std::int64_t steps = env0, seen = 0;
      detail::LockedSink<Env> sink{a, sh, steps};
      a.actor.abandon_episode(sink);
      while (!sh.stop.load() && steps - env0 < target) {
        {
          std::unique_lock<std::mutex> lk(sh.m);
          if (actor_blocked(lead) || sh.park_wanted) {
            sh.actor_waiting = true;
            still_wait(lk, [&] { return !actor_blocked(lead / 2); });
            sh.actor_waiting = false;
          }
          if (sh.published != seen) {
            a.actor.policy().params().copy_values_from(snapshot);
            seen = sh.published;
          }
        }
        const auto out = a.actor.step(env, sink, steps, verbose);
        if (!out.episode_ended) continue;
        std::unique_lock<std::mutex> lk(sh.m);
        sh.finished.push_back(out.episode);
        if (loop.checkpoint_due(steps)) {
          sh.checkpoint_wanted = true;
          sh.cv.notify_all();
          still_wait(lk, [&] { return !sh.checkpoint_wanted; });
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lk(sh.m);
      sh.actor_error = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lk(sh.m);
      sh.actor_done = true;
    }
    sh.cv.notify_all();
  });
  auto stop_actor = [&] {
    {
      std::lock_guard<std::mutex> lk(sh.m);
      sh.stop.store(true);
      sh.checkpoint_wanted = false;
    }
    sh.cv.notify_all();
    if (actor.joinable()) actor.join();
  };

  bool stop = false;
  try {
    while (!stop) {
      std::vector<EpisodeInfo> eps;
      bool can_learn = false, done = false, save = false;
      {
        std::unique_lock<std::mutex> lk(sh.m);
        auto allowed = [&] { return owed() >= 1.0 && learnable(); };
        auto ready = [&] { return sh.actor_done || allowed() || !sh.finished.empty() || sh.checkpoint_wanted; };
        if (!ready()) {
          sh.learner_waiting = true;
          sh.cv.wait_for(lk, std::chrono::milliseconds(50), ready);
          sh.learner_waiting = false;
        }
        if (sh.actor_error) break;  // stop at once: the exception is rethrown below
        eps.swap(sh.finished);
        a.run.env_steps = sh.steps;
        a.refresh_eval_statistics();  // for evaluations on this thread
        done = sh.actor_done;
        save = sh.checkpoint_wanted;
        if (owed() >= 1.0 && sh.steps >= a.cfg.warmup_steps && a.replay.sequences() > 0 &&
            !a.limiter.can_sample(a.per_step()))
          ++r.rate_limited;  // owed, and replay.max_transition_use holds it back
        if (allowed()) {
          a.replay.sample(a.sample_rng, a.cfg.batch_size, a.batch);
          a.normalize_batch();
          a.limiter.sampled(a.per_step());
          can_learn = true;
        }
        if (wake_actor()) sh.cv.notify_all();
      }
      for (const auto& e : eps) stop = loop.episode_ended(e, hooks) || stop;
      if (save) {  // the actor waits at an episode end; every finished episode is counted
        std::lock_guard<std::mutex> lk(sh.m);
        loop.checkpoint(a.run.env_steps);
        sh.checkpoint_wanted = false;
      }
      if (save) sh.cv.notify_all();
      if (can_learn) {
        stop = loop.learn(hooks) || stop;
        bool wake = false;
        {
          std::lock_guard<std::mutex> lk(sh.m);
          sh.learner_steps = a.learner.steps();
          if (a.behaviour_due()) {  // the actor thread adopts it (AgentCore's rule)
            snapshot.copy_values_from(a.learner.policy().params());
            ++sh.published;
          }
          wake = wake_actor();
        }
        if (wake) sh.cv.notify_all();
      }
      stop = loop.maybe_evaluate(a.run.env_steps, hooks) || stop;
      stop = hooks.status(loop.status(a.run.env_steps)) || stop;
      if (done && !can_learn) break;
    }
  } catch (...) {
    stop_actor();
    a.run.env_steps = sh.steps;
    throw;
  }
  stop_actor();
  a.run.env_steps = sh.steps;
  if (sh.actor_error) std::rethrow_exception(sh.actor_error);
  for (const auto& e : sh.finished) stop = loop.episode_ended(e, hooks) || stop;
  sh.finished.clear();
  r.stopped_by_callback = stop;
  r.aborted_episodes = a.actor.aborts().total;
  r.last_abort = a.actor.aborts().last;
}

}  // namespace hympo
