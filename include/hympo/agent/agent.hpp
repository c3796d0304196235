/// @file agent.hpp
/// `Agent<Env>`: the user's entry point (DESIGN section 8). It owns a Learner, a replay and the
/// acting policy, and runs the training loop on any type satisfying `hympo::Environment`:
///
///   hympo::Agent<MyEnv> agent(env.spec(), hympo::AgentConfig::small(), /*seed=*/1);
///   hympo::TrainResult r = agent.train(env, 20000);     // + optional callbacks
///   double mean_return = agent.evaluate(env, 10);       // policy mode: mean / argmax
///   hympo::Action<MyEnv::action_space> a = agent.act(observation);
///
/// Callbacks are trailing arguments of train(): objects with any of the optional hooks
///   on_episode(const EpisodeInfo&), on_update(const UpdateStats&), on_eval(const EvalInfo&)
/// each returning void or bool (true stops training). All hooks run on the calling thread.
///
/// Modes: single thread (default; same seed and binary give bit-identical results) or, with
/// AgentConfig::threaded, an actor thread stepping the environment while the calling thread
/// learns (the learner never runs ahead of updates_per_step x env steps).
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <exception>
#include <fstream>
#include <limits>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "hympo/agent/config.hpp"
#include "hympo/core/error.hpp"
#include "hympo/core/rng.hpp"
#include "hympo/core/types.hpp"
#include "hympo/env/env.hpp"
#include "hympo/io/checkpoint.hpp"
#include "hympo/io/policy.hpp"
#include "hympo/mpo/learner.hpp"
#include "hympo/replay/replay.hpp"

namespace hympo {

struct EpisodeInfo {
  std::int64_t episode = 0;    ///< 1-based count
  std::int64_t env_steps = 0;  ///< total env steps when it ended
  std::int64_t length = 0;
  double episode_return = 0;
};

struct EvalInfo {
  std::int64_t env_steps = 0;
  std::int64_t learner_steps = 0;
  double wall_s = 0;
  double mean_return = 0;
};

struct TrainResult {
  std::int64_t env_steps = 0;
  std::int64_t learner_steps = 0;
  std::int64_t episodes = 0;
  double wall_s = 0;
  double train_return = std::numeric_limits<double>::quiet_NaN();  ///< mean of the last 10 episodes
  double eval_return = std::numeric_limits<double>::quiet_NaN();   ///< last periodic evaluation
  std::vector<EvalInfo> evals;
  UpdateStats last_stats{};
  bool stopped_by_callback = false;
  /// Episodes ended by EpisodeAborted (a robot's safety stop, a timeout): their last good
  /// observation ends the episode in replay, the failed step is not counted.
  std::int64_t aborted_episodes = 0;
  std::string last_abort;  ///< the message of the latest abort
};

namespace agent_detail {
/// Counts consecutive EpisodeAborted and gives up (HardwareError) after `limit` in a row: a
/// robot that cannot complete a single step is not going to train.
struct AbortGuard {
  int limit = 10, in_a_row = 0;
  std::int64_t total = 0;
  std::string last;
  void aborted(const EpisodeAborted& e, const std::string& where) {
    ++total;
    last = e.what();
    if (++in_a_row >= limit)
      throw HardwareError(where + ": " + std::to_string(in_a_row) + " episodes aborted in a row; the last: " + last);
  }
  void ok() { in_a_row = 0; }
};

// Calls `hook` on the callback when the callback has that member (the hook's trailing return
// type makes it SFINAE-friendly); a result convertible to bool and true means "stop".
template <class C, class Hook>
bool call_hook(C& c, Hook&& hook) {
  if constexpr (std::is_invocable_v<Hook&, C&>) {
    using R = std::invoke_result_t<Hook&, C&>;
    if constexpr (std::is_convertible_v<R, bool>) return static_cast<bool>(hook(c));
    else {
      hook(c);
      return false;
    }
  }
  return false;
}
template <class C>
bool on_episode(C& c, const EpisodeInfo& e) {
  return call_hook(c, [&](auto& x) -> decltype(x.on_episode(e)) { return x.on_episode(e); });
}
template <class C>
bool on_update(C& c, const UpdateStats& s) {
  return call_hook(c, [&](auto& x) -> decltype(x.on_update(s)) { return x.on_update(s); });
}
template <class C>
bool on_eval(C& c, const EvalInfo& e) {
  return call_hook(c, [&](auto& x) -> decltype(x.on_eval(e)) { return x.on_eval(e); });
}
}  // namespace agent_detail

template <class Env>
class Agent {
  static_assert(check_environment<Env>());

 public:
  using env_type = Env;
  using action_space = typename Env::action_space;
  using Space = action_space;
  using S = Scalar;
  using Clock = std::chrono::steady_clock;

  /// The environment's suggested categorical prior (EnvSpec::initial_probs, e.g. ActOrRepeat's
  /// 95% repeat) is used when cfg.policy.initial_probs is empty.
  Agent(const EnvSpec& spec, const AgentConfig& cfg, std::uint64_t seed)
      : cfg_(with_spec_prior((cfg.validate(), cfg), spec)),
        spec_(spec),
        learner_(spec, cfg_.mpo, cfg_.policy, cfg_.critic, seed),
        actor_policy_(spec.observation_dims, cfg_.policy),
        act_policy_(spec.observation_dims, cfg_.policy),
        replay_(spec.observation_dims, cfg.replay.capacity, cfg.replay.sequence_length),
        limiter_(cfg.replay.max_transition_use, std::max<std::int64_t>(cfg.warmup_steps, 1)),
        env_rng_(seed, 0xe4),
        actor_rng_(seed, 0xac),
        eval_rng_(seed, 0xe7),
        sample_rng_(seed, 0x5a) {
    actor_policy_.params().copy_values_from(learner_.policy().params());
    act_policy_.params().copy_values_from(learner_.policy().params());
    actor_policy_.set_training(false);
    act_policy_.set_training(false);
    obs_.resize(spec.observation_dims, 1);
    actor_obs_.resize(spec.observation_dims, 1);
  }

  /// Trains for `env_steps` environment steps; periodic evaluations (AgentConfig::eval_every)
  /// run on a copy of `env`.
  template <class... Callbacks>
  TrainResult train(Env& env, std::int64_t env_steps, Callbacks&&... callbacks) {
    if constexpr (std::is_copy_constructible_v<Env>) {
      if (cfg_.eval_every > 0) {
        Env eval_env = env;
        return train(env, eval_env, env_steps, std::forward<Callbacks>(callbacks)...);
      }
    } else {
      if (cfg_.eval_every > 0)
        throw ConfigError("AgentConfig.eval_every > 0 needs a copyable environment or train(env, eval_env, steps)");
    }
    return train_impl(env, nullptr, env_steps, callbacks...);
  }

  /// As above, evaluating on `eval_env`.
  template <class... Callbacks>
  TrainResult train(Env& env, Env& eval_env, std::int64_t env_steps, Callbacks&&... callbacks) {
    return train_impl(env, &eval_env, env_steps, callbacks...);
  }

  /// Mean return over `episodes` episodes with the policy mode (mean / argmax) of the latest
  /// policy; uses its own random stream, so it does not change training.
  double evaluate(Env& env, int episodes) {
    if (episodes < 1) throw ConfigError("Agent::evaluate: episodes = " + std::to_string(episodes) + "; allowed >= 1");
    act_policy_.params().copy_values_from(learner_.policy().params());
    double total = 0;
    agent_detail::AbortGuard guard;
    for (int e = 0; e < episodes;) {
      try {  // an aborted episode (EpisodeAborted) is not counted and is run again
        double ret = 0;
        TimeStep ts = env.reset(eval_rng_);
        validate_timestep(spec_, ts, 0, true);
        std::int64_t t = 0;
        while (!ts.last()) {
          const Action<Space, S> a = act(ts.observation);
          ts = env.step(a);
          validate_timestep(spec_, ts, ++t, false);
          ret += ts.reward;
        }
        total += ret;
        ++e;
        guard.ok();
      } catch (const EpisodeAborted& ex) {
        guard.aborted(ex, spec_.name + ": Agent::evaluate");
      }
    }
    return total / episodes;
  }

  /// The policy mode at one observation, clipped to the bounds; allocation-free. A NaN or
  /// infinite observation entry raises EnvironmentError.
  template <class Obs>
  Action<Space, S> act(const Obs& observation) {
    load_observation(spec_, "Agent::act", observation, obs_);
    act_policy_.forward(obs_, act_dist_);
    act_dist_.mode(act_batch_);
    Action<Space, S> a = act_batch_.get(0);
    clip_to_bounds(spec_, a);
    return a;
  }

  Learner<Space, S>& learner() { return learner_; }
  const Learner<Space, S>& learner() const { return learner_; }
  const SequenceReplay<Space, S>& replay() const { return replay_; }
  const AgentConfig& config() const { return cfg_; }
  const EnvSpec& spec() const { return spec_; }
  /// Env steps taken by all train() calls of this agent (and of the run it was loaded from).
  std::int64_t total_env_steps() const { return total_env_steps_; }

  /// Writes everything needed to resume exactly (DESIGN section 7): the configuration, the
  /// environment's spec and action-space signature, the learner (networks, targets, Adam
  /// states, duals, RNG, counters), the acting policies, the replay contents, the rate
  /// limiter, the agent's four RNG streams and its step count. Atomic: on failure IoError is
  /// thrown and an existing file at `path` is left as it was.
  ///
  /// Resuming is exact for a checkpoint written between episodes: train(N) that ends at an
  /// episode boundary (or a checkpoint_every save, always at one), save, load, train(M) gives
  /// the same updates, returns and evaluations as the uninterrupted train(N + M), single-thread.
  void save(const std::string& path) const {
    io::Writer w;
    w.str(space_signature<Space>());
    w.template put<std::uint32_t>(sizeof(S));
    io::put_spec(w, spec_);
    io::put_config(w, cfg_);
    learner_.save_state(w);
    w.matrix(actor_policy_.params().value);
    w.matrix(act_policy_.params().value);
    replay_.save_state(w);
    limiter_.save_state(w);
    for (const Rng* g : {&env_rng_, &actor_rng_, &eval_rng_, &sample_rng_}) io::put_rng(w, *g);
    w.template put<std::int64_t>(total_env_steps_);
    io::atomic_write(path, io::seal(io::Kind::checkpoint, w.data()));
  }

  /// Writes the latest policy for deployment with PolicyRunner<Space> (io/policy.hpp): the
  /// network and the environment's spec only. Atomic; throws IoError.
  void export_policy(const std::string& path) const { io::save_policy(path, learner_.policy(), spec_); }

  /// An agent restored from a checkpoint of save(). Throws CheckpointError when the file is
  /// truncated, corrupt, of another format version, for another action space or scalar type,
  /// and IoError when it cannot be read. With `run`, the run settings (evaluation, progress,
  /// threading, checkpoint cadence and paths, CSV path) come from it; its learning fields must
  /// equal the checkpoint's, else CheckpointError names the first that differs. Without `run`
  /// the agent writes no files (no CSV, no checkpoints) until configured.
  static Agent load(const std::string& path, const AgentConfig* run = nullptr) {
    return load_bytes(io::read_file(path), path, run);
  }

  /// As load(), from the file's bytes (`name` is used in error messages). The networks'
  /// shapes are checked against the bytes left before anything is allocated; the replay's
  /// capacity is the configuration's (a checkpoint of a 2e6-transition replay legitimately
  /// asks for that storage).
  static Agent load_bytes(std::string_view bytes, const std::string& path, const AgentConfig* run = nullptr) {
    io::Reader r(io::unseal(bytes, io::Kind::checkpoint, path), "checkpoint " + path);
    const std::string sig = r.str("action space signature", 4096);
    if (sig != space_signature<Space>())
      r.fail("was written for action space \"" + sig + "\", this agent's is \"" + space_signature<Space>() + "\"");
    if (r.template get<std::uint32_t>("scalar size") != sizeof(S)) r.fail("was written with another scalar type");
    const EnvSpec spec = io::get_spec(r);
    AgentConfig cfg = io::get_config(r);
    if (run) cfg = io::merge_run_config(r, cfg, *run);
    else cfg.checkpoint_every = 0;  // no paths are stored: without `run`, no files are written
    try {
      cfg.validate();
      validate_spec<Space>(spec);
    } catch (const ConfigError& e) {
      r.fail(std::string("holds an invalid configuration: ") + e.what());
    }
    const double obs = static_cast<double>(spec.observation_dims);
    r.need(sizeof(S) * (io::mlp_weight_count(obs, cfg.policy.hidden, static_cast<double>(PolicyNetwork<Space, S>::head_rows)) +
                        io::mlp_weight_count(obs + Space::continuous_dims + Space::logits_dims, cfg.critic.hidden, 1.0)),
           "the networks' parameters");
    Agent a(spec, cfg, 0);
    a.learner_.load_state(r);
    r.matrix(a.actor_policy_.params().value, "actor policy parameters");
    r.matrix(a.act_policy_.params().value, "evaluation policy parameters");
    a.replay_.load_state(r);
    a.limiter_.load_state(r);
    for (Rng* g : {&a.env_rng_, &a.actor_rng_, &a.eval_rng_, &a.sample_rng_}) io::get_rng(r, *g);
    a.total_env_steps_ = r.template get<std::int64_t>("env step count");
    if (a.total_env_steps_ < 0) r.fail("negative env step count");
    r.expect_end();
    return a;
  }

 private:
  static AgentConfig with_spec_prior(AgentConfig cfg, const EnvSpec& spec) {
    if (cfg.policy.initial_probs.empty() && !spec.initial_probs.empty()) {
      cfg.policy.initial_probs = spec.initial_probs;
      cfg.policy.initial_probs.resize(static_cast<std::size_t>(Space::discrete_dims));
      try {
        PolicyNetwork<Space, S>::validate(cfg.policy);
      } catch (const ConfigError& e) {
        throw ConfigError(spec.name + ": EnvSpec::initial_probs: " + e.what());
      }
    }
    return cfg;
  }

  // One exploratory action from the acting policy: unclipped sample and its log-prob.
  template <class Obs>
  void explore(const Obs& observation, Action<Space, S>& sampled, double& log_prob) {
    actor_obs_.col(0) = observation.template cast<S>();
    actor_policy_.forward(actor_obs_, actor_dist_);
    actor_dist_.sample(actor_rng_, 1, actor_batch_);
    actor_dist_.log_prob(actor_batch_, 1, actor_logp_);
    sampled = actor_batch_.get(0);
    log_prob = static_cast<double>(actor_logp_(0));
  }

  struct Progress {
    Clock::time_point start = Clock::now(), last = Clock::now();
    std::int64_t last_updates = 0;
    double since(Clock::time_point t) const { return std::chrono::duration<double>(Clock::now() - t).count(); }
  };

  template <class... C>
  TrainResult train_impl(Env& env, Env* eval_env, std::int64_t env_steps, C&... cbs) {
    if (env_steps < 0) throw ConfigError("Agent::train: env_steps = " + std::to_string(env_steps) + "; allowed >= 0");
    validate_spec<Space>(env.spec());
    TrainResult r;
    Progress prog;
    std::ofstream csv;
    if (!cfg_.csv_path.empty()) {
      csv.open(cfg_.csv_path);
      if (!csv) throw Error("Agent::train: cannot write the learning curve to " + cfg_.csv_path);
      csv << "env_steps,learner_steps,episodes,wall_s,train_return,eval_return,critic_loss,temperature,"
             "kl_q_rel,kl_mean_rel,kl_std_rel,kl_discrete_rel,std_min,std_max,q_mean\n";
    }
    auto csv_row = [&](double eval_return) {
      if (!csv) return;
      const auto& s = r.last_stats;
      csv << total_env_steps_ << ',' << learner_.steps() << ',' << r.episodes << ',' << prog.since(prog.start) << ','
          << r.train_return << ',' << eval_return << ',' << s.critic_loss << ',' << s.temperature << ','
          << s.kl_q_rel << ',' << s.kl_mean_rel << ',' << s.kl_std_rel << ',' << s.kl_discrete_rel << ','
          << s.std_min << ',' << s.std_max << ',' << s.q_mean << '\n';
      csv.flush();
    };
    std::deque<double> recent;
    auto finish_episode = [&](const EpisodeInfo& info) -> bool {
      ++r.episodes;
      recent.push_back(info.episode_return);
      if (recent.size() > 10) recent.pop_front();
      double sum = 0;
      for (double v : recent) sum += v;
      r.train_return = sum / static_cast<double>(recent.size());
      return ((int(agent_detail::on_episode(cbs, info)) + ... + 0) > 0);
    };
    auto run_eval = [&]() -> bool {
      if (!eval_env) return false;
      EvalInfo e;
      e.env_steps = total_env_steps_;
      e.learner_steps = learner_.steps();
      e.mean_return = evaluate(*eval_env, cfg_.eval_episodes);
      e.wall_s = prog.since(prog.start);
      r.eval_return = e.mean_return;
      r.evals.push_back(e);
      csv_row(e.mean_return);
      return ((int(agent_detail::on_eval(cbs, e)) + ... + 0) > 0);
    };
    auto progress = [&](bool force) {
      if (cfg_.progress_seconds <= 0) return;
      const double dt = prog.since(prog.last);
      if (!force && dt < cfg_.progress_seconds) return;
      const double ups = dt > 0 ? static_cast<double>(r.learner_steps - prog.last_updates) / dt : 0.0;
      const double elapsed = prog.since(prog.start);
      const double eta_s = r.env_steps > 0 ? elapsed * static_cast<double>(env_steps - r.env_steps) /
                                                 static_cast<double>(r.env_steps)
                                           : 0.0;
      const auto& s = r.last_stats;
      std::fprintf(stderr,
                   "[hympo] step %lld/%lld  ep %lld  return %.1f  eval %.1f  upd %lld (%.0f/s)  eta %.3g  "
                   "kl/eps q %.2f mean %.2f std %.2f disc %.2f  sigma [%.3g, %.3g]  ETA %.0fs\n",
                   static_cast<long long>(r.env_steps), static_cast<long long>(env_steps),
                   static_cast<long long>(r.episodes), r.train_return, r.eval_return,
                   static_cast<long long>(r.learner_steps), ups, s.temperature, s.kl_q_rel, s.kl_mean_rel,
                   s.kl_std_rel, s.kl_discrete_rel, s.std_min, s.std_max, eta_s);
      prog.last = Clock::now();
      prog.last_updates = r.learner_steps;
    };

    if (cfg_.threaded)
      train_threaded(env, env_steps, r, finish_episode, run_eval, progress, cbs...);
    else
      train_single(env, env_steps, r, finish_episode, run_eval, progress, cbs...);

    r.learner_steps = learner_.steps();
    r.wall_s = prog.since(prog.start);
    progress(true);
    csv_row(r.eval_return);
    act_policy_.params().copy_values_from(learner_.policy().params());
    return r;
  }

  template <class FinishEpisode, class RunEval, class ProgressFn, class... C>
  void train_single(Env& env, std::int64_t env_steps, TrainResult& r, FinishEpisode& finish_episode,
                    RunEval& run_eval, ProgressFn& progress, C&... cbs) {
    const std::int64_t per_step = static_cast<std::int64_t>(cfg_.batch_size * cfg_.replay.sequence_length);
    // An episode starts at the top of the step that needs it, so that everything done after
    // an episode's last step (learner updates, evaluation, a checkpoint) happens before the
    // next reset: a run resumed from a checkpoint written there continues exactly as the
    // uninterrupted run does.
    TimeStep ts;
    bool need_reset = true;
    EpisodeInfo ep;
    Action<Space, S> sampled;
    double budget = 0;
    bool stop = false;
    const std::int64_t every = cfg_.checkpoint_every;
    std::int64_t next_checkpoint = every > 0 ? (total_env_steps_ / every + 1) * every : 0;
    agent_detail::AbortGuard guard;
    auto aborted = [&](const EpisodeAborted& e) {
      guard.aborted(e, spec_.name + ": Agent::train");
      r.aborted_episodes = guard.total;
      r.last_abort = guard.last;
      if (cfg_.progress_seconds > 0) std::fprintf(stderr, "[hympo] episode aborted: %s\n", e.what());
      ep = EpisodeInfo{};
      need_reset = true;
    };
    for (std::int64_t i = 0; i < env_steps && !stop; ++i) {
      if (need_reset) {
        try {
          ts = env.reset(env_rng_);
        } catch (const EpisodeAborted& e) {
          aborted(e);
          --i;  // no step was taken
          continue;
        }
        validate_timestep(spec_, ts, total_env_steps_, true);
        replay_.begin_episode(ts.observation);
        need_reset = false;
      }
      double logp = 0;
      explore(ts.observation, sampled, logp);
      Action<Space, S> applied = sampled;
      clip_to_bounds(spec_, applied);
      try {
        ts = env.step(applied);
      } catch (const EpisodeAborted& e) {
        replay_.end_episode();  // the episode ends at its last good observation
        aborted(e);
        --i;
        continue;
      }
      guard.ok();
      ++total_env_steps_;
      validate_timestep(spec_, ts, total_env_steps_, false);
      replay_.add(sampled, ts.reward, ts.discount, logp, ts.observation);
      limiter_.inserted();
      ++r.env_steps;
      ++ep.length;
      ep.episode_return += ts.reward;
      if (ts.last()) {
        replay_.end_episode();
        ep.episode = r.episodes + 1;
        ep.env_steps = r.env_steps;
        stop = finish_episode(ep) || stop;
        ep = EpisodeInfo{};
        need_reset = true;
      }
      if (total_env_steps_ >= cfg_.warmup_steps) {
        budget = std::min(budget + cfg_.updates_per_step, cfg_.updates_per_step + 1.0);
        while (budget >= 1.0 && !stop && replay_.sequences() > 0 && limiter_.can_sample(per_step)) {
          replay_.sample(sample_rng_, cfg_.batch_size, batch_);
          limiter_.sampled(per_step);
          r.last_stats = learner_.step(batch_);
          r.learner_steps = learner_.steps();
          budget -= 1.0;
          if (learner_.steps() % cfg_.actor_update_period == 0)
            actor_policy_.params().copy_values_from(learner_.policy().params());
          stop = ((int(agent_detail::on_update(cbs, r.last_stats)) + ... + 0) > 0) || stop;
        }
      }
      if (cfg_.eval_every > 0 && total_env_steps_ % cfg_.eval_every == 0) stop = run_eval() || stop;
      if (need_reset && every > 0 && total_env_steps_ >= next_checkpoint) {
        save(cfg_.checkpoint_path);
        next_checkpoint = (total_env_steps_ / every + 1) * every;
      }
      progress(false);
    }
    r.stopped_by_callback = stop;
  }

  template <class FinishEpisode, class RunEval, class ProgressFn, class... C>
  void train_threaded(Env& env, std::int64_t env_steps, TrainResult& r, FinishEpisode& finish_episode,
                      RunEval& run_eval, ProgressFn& progress, C&... cbs) {
    const std::int64_t per_step = static_cast<std::int64_t>(cfg_.batch_size * cfg_.replay.sequence_length);
    std::mutex m;
    std::condition_variable cv;
    std::atomic<bool> stop{false};
    bool actor_done = false;
    std::int64_t steps_done = 0;  // env steps (guarded by m)
    std::vector<EpisodeInfo> finished;  // handed from the actor to this thread (guarded by m)
    std::int64_t published = 0, seen = 0;  // policy snapshot versions (guarded by m)
    nn::Parameters<S> snapshot = learner_.policy().params();
    std::exception_ptr actor_error;
    std::int64_t aborted_total = 0;  // (guarded by m)
    std::string last_abort;          // (guarded by m)

    std::thread actor([&] {
      try {
        agent_detail::AbortGuard guard;
        TimeStep ts;
        auto start_episode = [&] {  // resets until one succeeds (or the guard gives up)
          for (;;) {
            try {
              ts = env.reset(env_rng_);
              break;
            } catch (const EpisodeAborted& e) {
              guard.aborted(e, spec_.name + ": Agent::train");
              std::lock_guard<std::mutex> lk(m);
              aborted_total = guard.total;
              last_abort = guard.last;
            }
          }
          validate_timestep(spec_, ts, steps_done, true);
          std::lock_guard<std::mutex> lk(m);
          replay_.begin_episode(ts.observation);
        };
        start_episode();
        EpisodeInfo ep;
        Action<Space, S> sampled;
        for (std::int64_t i = 0; i < env_steps && !stop.load(); ++i) {
          {
            std::lock_guard<std::mutex> lk(m);
            if (published != seen) {
              actor_policy_.params().copy_values_from(snapshot);
              seen = published;
            }
          }
          double logp = 0;
          explore(ts.observation, sampled, logp);
          Action<Space, S> applied = sampled;
          clip_to_bounds(spec_, applied);
          try {
            ts = env.step(applied);
          } catch (const EpisodeAborted& e) {
            {
              std::lock_guard<std::mutex> lk(m);
              replay_.end_episode();
            }
            guard.aborted(e, spec_.name + ": Agent::train");
            {
              std::lock_guard<std::mutex> lk(m);
              aborted_total = guard.total;
              last_abort = guard.last;
            }
            if (cfg_.progress_seconds > 0) std::fprintf(stderr, "[hympo] episode aborted: %s\n", e.what());
            ep = EpisodeInfo{};
            --i;
            start_episode();
            continue;
          }
          guard.ok();
          validate_timestep(spec_, ts, i + 1, false);
          ++ep.length;
          ep.episode_return += ts.reward;
          bool episode_over = false;
          {
            std::lock_guard<std::mutex> lk(m);
            replay_.add(sampled, ts.reward, ts.discount, logp, ts.observation);
            limiter_.inserted();
            ++steps_done;
            if (ts.last()) {
              replay_.end_episode();
              ep.env_steps = steps_done;
              finished.push_back(ep);
              ep = EpisodeInfo{};
              episode_over = true;
            }
          }
          cv.notify_one();
          if (episode_over) start_episode();
        }
      } catch (...) {
        actor_error = std::current_exception();
      }
      std::lock_guard<std::mutex> lk(m);
      actor_done = true;
      cv.notify_one();
    });

    std::int64_t next_eval = cfg_.eval_every;
    bool stop_local = false;
    while (!stop_local) {
      std::vector<EpisodeInfo> eps;
      bool can_learn = false, done = false;
      {
        std::unique_lock<std::mutex> lk(m);
        auto allowed = [&] {
          const double budget =
              cfg_.updates_per_step * static_cast<double>(steps_done - cfg_.warmup_steps + 1) -
              static_cast<double>(learner_.steps());
          return steps_done >= cfg_.warmup_steps && budget >= 1.0 && replay_.sequences() > 0 &&
                 limiter_.can_sample(per_step);
        };
        cv.wait_for(lk, std::chrono::milliseconds(50), [&] { return actor_done || allowed() || !finished.empty(); });
        eps.swap(finished);
        r.env_steps = steps_done;
        done = actor_done;
        if (allowed()) {
          replay_.sample(sample_rng_, cfg_.batch_size, batch_);
          limiter_.sampled(per_step);
          can_learn = true;
        }
      }
      for (auto& e : eps) {
        e.episode = r.episodes + 1;
        stop_local = finish_episode(e) || stop_local;
      }
      if (can_learn) {
        r.last_stats = learner_.step(batch_);
        r.learner_steps = learner_.steps();
        if (learner_.steps() % cfg_.actor_update_period == 0) {
          std::lock_guard<std::mutex> lk(m);
          snapshot.copy_values_from(learner_.policy().params());
          ++published;
        }
        stop_local = ((int(agent_detail::on_update(cbs, r.last_stats)) + ... + 0) > 0) || stop_local;
      }
      if (cfg_.eval_every > 0 && r.env_steps >= next_eval) {
        next_eval += cfg_.eval_every;
        stop_local = run_eval() || stop_local;
      }
      progress(false);
      if (done && !can_learn) break;
    }
    stop.store(true);
    actor.join();
    total_env_steps_ += r.env_steps;
    r.stopped_by_callback = stop_local;
    r.aborted_episodes = aborted_total;
    r.last_abort = last_abort;
    if (actor_error) std::rethrow_exception(actor_error);
  }

  AgentConfig cfg_;
  EnvSpec spec_;
  Learner<Space, S> learner_;
  PolicyNetwork<Space, S> actor_policy_, act_policy_;
  SequenceReplay<Space, S> replay_;
  RateLimiter limiter_;
  Rng env_rng_, actor_rng_, eval_rng_, sample_rng_;
  std::int64_t total_env_steps_ = 0;
  SequenceBatch<Space, S> batch_;
  MatrixXT<S> obs_, actor_obs_;  // act()/evaluate() and the actor have their own buffers (threaded mode)
  HybridDistribution<Space, S> actor_dist_, act_dist_;
  ActionBatch<Space, S> actor_batch_, act_batch_;
  RowVectorXT<S> actor_logp_;
};

}  // namespace hympo
