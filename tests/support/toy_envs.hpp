// SPDX-License-Identifier: Apache-2.0
// Small environments for the learner and agent tests.
#pragma once

#include <hympo/hympo.hpp>

#include <cmath>
#include <limits>

namespace toy {

/// A small, quiet agent configuration for fast tests: two hidden layers of `hidden` units.
inline hympo::AgentConfig tiny_config(hympo::Index hidden = 16, hympo::Index batch = 16, std::int64_t warmup = 100,
                                      hympo::Index capacity = 5000) {
  hympo::AgentConfig c = hympo::AgentConfig::small();
  c.policy.hidden = {hidden, hidden};
  c.critic.hidden = {hidden, hidden};
  c.batch_size = batch;
  c.warmup_steps = warmup;
  c.replay.capacity = capacity;
  return c;
}

/// Run options for tests: no progress line (everything else off too unless set).
/// Threaded runs also put the learner step on a pool of 2 threads (the actor thread, the
/// learner's and its pool's all run at once: what the ThreadSanitizer suite checks).
inline hympo::TrainOptions quiet(bool threaded = false) {
  hympo::TrainOptions o;
  o.progress_seconds = 0;
  o.threaded = threaded;
  if (threaded) o.learner_threads = 2;
  return o;
}

/// A 1-D point mass to be brought to x = 0: a continuous force in [-1, 1] and a gear
/// (0: force x 0.25, 1: force x 1). dt 0.1, 40 steps, start x ~ U(-1, 1), v = 0.
/// Reward -|x| per step: doing nothing scores about -20, a good controller about -5.
struct PointMass {
  using action_space = hympo::HybridSpace<hympo::Continuous<1>, hympo::Categorical<2>>;
  double x = 0, v = 0;
  int t = 0;
  hympo::EnvSpec spec() const {
    hympo::EnvSpec s;
    s.name = "point-mass";
    s.observation_dims = 2;
    s.action_low = hympo::VectorX::Constant(1, -1.0f);
    s.action_high = hympo::VectorX::Constant(1, 1.0f);
    return s;
  }
  hympo::TimeStep reset(hympo::Rng& rng) {
    x = rng.uniform(-1.0, 1.0);
    v = 0;
    t = 0;
    return {hympo::StepType::first, 0.0, 1.0, obs()};
  }
  hympo::TimeStep step(const hympo::Action<action_space>& a) {
    const double gear = a.discrete[0] == 1 ? 1.0 : 0.25;
    v = 0.9 * v + 0.1 * 4.0 * gear * a.continuous(0);
    x += 0.1 * v;
    ++t;
    return {t >= 40 ? hympo::StepType::last : hympo::StepType::mid, -std::abs(x), 1.0, obs()};
  }
  hympo::VectorX obs() const {
    hympo::VectorX o(2);
    o << static_cast<float>(x), static_cast<float>(v);
    return o;
  }
};

/// An environment that starts returning NaN (or a wrong-sized observation) at a given step.
struct Faulty {
  using action_space = hympo::HybridSpace<hympo::Continuous<1>>;
  int bad_at = 3;
  bool wrong_size = false;
  int t = 0;
  hympo::EnvSpec spec() const {
    hympo::EnvSpec s;
    s.name = "faulty-env";
    s.observation_dims = 2;
    s.action_low = hympo::VectorX::Constant(1, -1.0f);
    s.action_high = hympo::VectorX::Constant(1, 1.0f);
    return s;
  }
  hympo::TimeStep reset(hympo::Rng&) {
    t = 0;
    return {hympo::StepType::first, 0.0, 1.0, hympo::VectorX::Zero(2)};
  }
  hympo::TimeStep step(const hympo::Action<action_space>&) {
    ++t;
    hympo::TimeStep ts{hympo::StepType::mid, 1.0, 1.0, hympo::VectorX::Zero(wrong_size && t >= bad_at ? 3 : 2)};
    if (!wrong_size && t >= bad_at) ts.observation(1) = std::numeric_limits<float>::quiet_NaN();
    return ts;
  }
};

/// The point mass, and an evaluation that can be made to fail: `throw_at_reset` > 0 throws
/// an EnvironmentError at that reset (counted over the object's life).
struct FailingEval : PointMass {
  int throw_at_reset = 0, resets = 0;
  hympo::EnvSpec spec() const {
    hympo::EnvSpec s = PointMass::spec();
    return s;
  }
  hympo::TimeStep reset(hympo::Rng& rng) {
    if (throw_at_reset > 0 && ++resets >= throw_at_reset) throw hympo::EnvironmentError("eval env refused the reset");
    return PointMass::reset(rng);
  }
};

}  // namespace toy
