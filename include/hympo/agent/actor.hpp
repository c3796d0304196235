/// @file actor.hpp
/// `Actor<Env>`: one exploratory environment step with everything around it, the same in the
/// single-thread and the threaded loop: the lazy reset (an episode starts at the top of the
/// step that needs it, so that whatever follows an episode's last step - learner updates, an
/// evaluation, a checkpoint - happens before the next reset and a checkpoint written there
/// resumes exactly), the sample from the acting policy and its log-prob, clipping, the checks
/// of what the environment returns (errors carry the agent's total step count), and the
/// bookkeeping of an aborted episode (EpisodeAborted: the episode ends in replay at its last
/// good observation, the failed step is not counted; HardwareError after 10 in a row).
///
/// An environment's action masks (TimeStep::action_mask) restrict the sample to the valid
/// choices and go to replay with their observations.
///
/// Uniform exploration (AgentConfig::uniform_exploration = e > 0): with probability e the
/// action is drawn uniformly instead (each continuous dimension within its bounds, each
/// categorical dimension among its valid choices), and the stored behaviour log-prob is the
/// mixture's, log((1 - e) pi(a) + e u(a)), which Retrace's importance weights correct for.
/// With a schedule (uniform_exploration_initial and _steps) e depends on the step count that
/// step() is given (UniformExploration::at).
///
/// Replay writes go through a `Sink` (begin_episode, add, end_episode), so the threaded loop
/// can hold its lock around them and nothing else; the sink also updates the observation
/// statistics and normalises the acting policy's input (normalize).
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "hympo/agent/train_result.hpp"
#include "hympo/core/error.hpp"
#include "hympo/core/linkage.hpp"
#include "hympo/core/rng.hpp"
#include "hympo/core/types.hpp"
#include "hympo/distributions/hybrid.hpp"
#include "hympo/env/env.hpp"
#include "hympo/networks/policy_network.hpp"

namespace hympo {

/// Counts consecutive EpisodeAborted and gives up (HardwareError) after `limit` in a row: a
/// robot that cannot complete a single step is not going to train.
struct AbortGuard {
  int limit = 10, in_a_row = 0;
  std::int64_t total = 0;
  std::string last;
  void aborted(const EpisodeAborted& e, const std::string& where);
  void ok() { in_a_row = 0; }
};

#if HYMPO_HEADER_DEFINITIONS  // inline header-only, else compiled once in src/hympo_kernels.cpp (core/linkage.hpp)

HYMPO_DEF void AbortGuard::aborted(const EpisodeAborted& e, const std::string& where) {
  ++total;
  last = e.what();
  if (++in_a_row >= limit)
    throw HardwareError(where + ": " + std::to_string(in_a_row) + " episodes aborted in a row; the last: " + last);
}

#endif  // HYMPO_HEADER_DEFINITIONS

/// The uniform-action probability and its linear schedule (AgentConfig::uniform_exploration,
/// _initial, _steps); a plain probability converts to one without a schedule.
struct UniformExploration {
  double final_e = 0.0, initial_e = 0.0;
  std::int64_t steps = 0;
  UniformExploration() = default;
  UniformExploration(double e) : final_e(e) {}  // NOLINT: a constant probability
  UniformExploration(double e, double initial, std::int64_t over) : final_e(e), initial_e(initial), steps(over) {}
  /// The probability at env step `t` (0-based: the step about to be taken).
  double at(std::int64_t t) const {
    if (steps <= 0 || t >= steps) return final_e;
    return initial_e + (final_e - initial_e) * (static_cast<double>(t) / static_cast<double>(steps));
  }
  /// True when some step can explore uniformly.
  bool any() const { return final_e > 0.0 || (steps > 0 && initial_e > 0.0); }
};

/// AgentConfig's uniform exploration, with its schedule.
template <class Config>
UniformExploration uniform_exploration_of(const Config& c) {
  return {c.uniform_exploration, c.uniform_exploration_initial, c.uniform_exploration_steps};
}

template <class Env>
class Actor {
 public:
  using Space = typename Env::action_space;
  using S = Scalar;

  /// What one call of step() did.
  struct Outcome {
    bool stepped = false;        ///< an env step was taken and stored (false: the episode was aborted)
    bool episode_ended = false;  ///< that step ended the episode; `episode` describes it
    EpisodeInfo episode{};
  };

  Actor() = default;
  /// `uniform_exploration`: AgentConfig's (uniform_exploration_of); when it can explore, the
  /// action bounds must be finite.
  Actor(const EnvSpec& spec, const PolicyConfig& policy, std::uint64_t seed,
        UniformExploration uniform_exploration = {})
      : spec_(spec),
        policy_(space_shape<Space>(spec), spec.observation_dims, policy),
        env_rng_(seed, 0xe4),
        rng_(seed, 0xac),
        uniform_(uniform_exploration) {
    if (uniform_.any())
      for (Index i = 0; i < spec.action_low.size(); ++i)
        if (!std::isfinite(static_cast<double>(spec.action_low(i))) ||
            !std::isfinite(static_cast<double>(spec.action_high(i))))
          throw ConfigError(spec.name + ": AgentConfig.uniform_exploration is " +
                            detail::number_text(uniform_.final_e > 0.0 ? uniform_.final_e : uniform_.initial_e) +
                            ", but continuous action dimension " + std::to_string(i) + " has the bounds [" +
                            detail::number_text(spec.action_low(i)) + ", " + detail::number_text(spec.action_high(i)) +
                            "]; a uniform draw needs finite bounds");
    policy_.set_training(false);
    obs_.resize(spec.observation_dims, 1);
    dist_.set_shape(policy_.shape());
    batch_.set_shape(policy_.shape());
    if constexpr (is_dynamic_space<Space>) sampled_ = applied_ = Action<Space, S>(shape_value(policy_.shape()));
  }

  /// One step on `env`: resets first when the previous episode is over. `env_steps` is the
  /// agent's step counter (incremented for a step taken; used in error messages).
  template <class Sink>
  Outcome step(Env& env, Sink& sink, std::int64_t& env_steps, bool verbose) {
    Outcome out;
    try {
      if (need_reset_) {
        ts_ = env.reset(env_rng_);
        validate_timestep(spec_, ts_, env_steps, true);
        validate_action_mask(spec_, policy_.shape().choice_list(), ts_, env_steps);
        sink.begin_episode(ts_.observation, ts_.action_mask);
        need_reset_ = false;
        ep_ = EpisodeInfo{};
      }
      explore(ts_.observation, ts_.action_mask, sink, uniform_.at(env_steps));
      applied_ = sampled_;
      clip_to_bounds(spec_, applied_, "the acting policy");
      ts_ = env.step(applied_);
    } catch (const EpisodeAborted& e) {
      if (!need_reset_) sink.end_episode();  // the episode ends at its last good observation
      need_reset_ = true;
      guard_.aborted(e, spec_.name + ": Agent::train");
      if (verbose) std::fprintf(stderr, "[hympo] episode aborted: %s\n", e.what());
      return out;
    }
    guard_.ok();
    ++env_steps;
    validate_timestep(spec_, ts_, env_steps, false);
    validate_action_mask(spec_, policy_.shape().choice_list(), ts_, env_steps);
    sink.add(sampled_, ts_.reward, ts_.discount, logp_, ts_.observation, ts_.action_mask);
    out.stepped = true;
    ++ep_.length;
    ep_.episode_return += ts_.reward;
    if (ts_.last()) {
      sink.end_episode();
      need_reset_ = true;
      out.episode_ended = true;
      out.episode = ep_;
      out.episode.env_steps = env_steps;
    }
    return out;
  }

  /// Ends an unfinished episode where it stands (a train() call that stopped mid-episode is
  /// followed by one that starts a new episode: the environment may have been used in
  /// between, e.g. by an evaluation).
  template <class Sink>
  void abandon_episode(Sink& sink) {
    if (need_reset_) return;
    sink.end_episode();
    need_reset_ = true;
  }

  /// True between episodes (the next step() resets): where checkpoints are written.
  bool between_episodes() const { return need_reset_; }
  PolicyNetwork<Space, S>& policy() { return policy_; }
  const PolicyNetwork<Space, S>& policy() const { return policy_; }
  Rng& env_rng() { return env_rng_; }
  const Rng& env_rng() const { return env_rng_; }
  Rng& rng() { return rng_; }
  const Rng& rng() const { return rng_; }
  const AbortGuard& aborts() const { return guard_; }

 private:
  // The unclipped sample of the acting policy among the valid choices (`mask`, the time
  // step's) and its log-prob under that masked policy; the observation passed the checks of
  // validate_timestep, and load_observation also refuses one that overflows S.
  template <class Obs, class Sink>
  void explore(const Obs& observation, const ChoiceMask& mask, Sink& sink, double e) {
    load_observation(spec_, "the acting policy", observation, obs_);
    sink.normalize(obs_);
    policy_.forward(obs_, dist_);
    dist_.check_logits(spec_.name, "the acting policy");
    dist_.mask(mask, "the acting policy");
    dist_.sample(rng_, 1, batch_);
    dist_.log_prob(batch_, 1, logp_batch_);
    batch_.get(0, sampled_);
    logp_ = static_cast<double>(logp_batch_(0));
    if (e > 0.0) mix_uniform(mask, e);
  }

  // Uniform exploration (see the file's comment): one draw decides, a uniform action replaces
  // the sample, and logp_ becomes the mixture's log-density at the action taken.
  void mix_uniform(const ChoiceMask& mask, double e) {
    const auto choices = policy_.shape().choice_list();
    auto valid = [&](Index at, int a) { return mask.size() == 0 || mask(at + a) != 0; };
    if (rng_.uniform() < e) {
      for (Index i = 0; i < sampled_.continuous.size(); ++i)
        sampled_.continuous(i) = static_cast<S>(rng_.uniform(spec_.action_low(i), spec_.action_high(i)));
      Index at = 0;
      for (std::size_t j = 0; j < choices.size(); ++j) {
        int n = 0;
        for (int a = 0; a < choices[j]; ++a) n += valid(at, a);
        auto pick = static_cast<int>(rng_.uniform_int(static_cast<std::uint64_t>(n)));
        for (int a = 0; a < choices[j]; ++a)
          if (valid(at, a) && pick-- == 0) {
            sampled_.discrete[j] = a;
            break;
          }
        at += choices[j];
      }
      batch_.set(0, sampled_);
      dist_.log_prob(batch_, 1, logp_batch_);  // the policy's log-density at the uniform action
    }
    const double log_pi = static_cast<double>(logp_batch_(0));
    double log_u = 0.0;
    bool inside = true;  // a Gaussian sample beyond the bounds has uniform density 0
    for (Index i = 0; i < sampled_.continuous.size(); ++i) {
      const double v = static_cast<double>(sampled_.continuous(i));
      const double lo = static_cast<double>(spec_.action_low(i)), hi = static_cast<double>(spec_.action_high(i));
      inside = inside && v >= lo && v <= hi;
      log_u -= std::log(hi - lo);
    }
    Index at = 0;
    for (std::size_t j = 0; j < choices.size(); ++j) {
      int n = 0;
      for (int a = 0; a < choices[j]; ++a) n += valid(at, a);
      log_u -= std::log(static_cast<double>(n));
      at += choices[j];
    }
    if (e >= 1.0) {  // the uniform draw alone (a schedule's start may be 1)
      logp_ = log_u;
      return;
    }
    const double a = std::log1p(-e) + log_pi;
    if (!inside) {
      logp_ = a;
      return;
    }
    const double b = std::log(e) + log_u, m = std::max(a, b);
    logp_ = m + std::log(std::exp(a - m) + std::exp(b - m));
  }

  EnvSpec spec_;
  PolicyNetwork<Space, S> policy_;
  Rng env_rng_, rng_;
  AbortGuard guard_;
  TimeStep ts_;
  bool need_reset_ = true;
  EpisodeInfo ep_;
  Action<Space, S> sampled_, applied_;
  double logp_ = 0;
  UniformExploration uniform_;  ///< AgentConfig::uniform_exploration and its schedule
  MatrixXT<S> obs_;
  HybridDistribution<Space, S> dist_;
  ActionBatch<Space, S> batch_;
  RowVectorXT<S> logp_batch_;
};

}  // namespace hympo
