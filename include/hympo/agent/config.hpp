/// @file config.hpp
/// `AgentConfig`: everything an Agent needs (MPO step, networks, replay, schedule), validated
/// as a whole; `AgentConfig::small()` is the CPU preset for pendulum-sized tasks.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <string>
#include <type_traits>

#include "hympo/core/error.hpp"
#include "hympo/core/types.hpp"
#include "hympo/mpo/config.hpp"
#include "hympo/networks/policy_network.hpp"
#include "hympo/networks/q_network.hpp"

namespace hympo {

struct ReplayConfig {
  Index capacity = 2'000'000;      ///< transitions (paper: 2,000,000)
  Index sequence_length = 6;       ///< T transitions per sampled sequence (Retrace horizon)
  double max_transition_use = 500; ///< cap on sampled transitions per inserted one (paper: 500; 0 = no cap)
};

struct AgentConfig {
  MpoConfig mpo{};
  PolicyConfig policy{};
  QConfig critic{};
  ReplayConfig replay{};
  Index batch_size = 512;            ///< sequences per learner step (512 x T=6 = the paper's 3072 transitions)
  std::int64_t warmup_steps = 10'000;  ///< env steps before the first learner step
  double updates_per_step = 1.0;     ///< learner steps per env step after warm-up (may be fractional)
  std::int64_t actor_update_period = 1;  ///< learner steps between refreshes of the acting policy
  std::int64_t eval_every = 0;       ///< env steps between evaluations during train() (0: none)
  int eval_episodes = 10;            ///< episodes per periodic evaluation
  bool threaded = false;             ///< actor thread + learner thread (else one deterministic thread)
  double progress_seconds = 2.0;     ///< seconds between progress lines on stderr (0: silent)
  std::string csv_path{};            ///< learning curve (one row per evaluation and at the end); empty: none
  /// During train(): write a checkpoint to checkpoint_path at the first episode end at or after
  /// every multiple of checkpoint_every env steps (0: never). Atomic: an interrupted save leaves
  /// the previous checkpoint intact.
  std::int64_t checkpoint_every = 0;
  std::string checkpoint_path{};

  /// The CPU preset for small tasks (pendulum-sized): 64x64 networks, 64 sequences of 5, looser
  /// trust regions, faster targets; trains the pendulum in well under a minute of learner time.
  static AgentConfig small() {
    AgentConfig c;
    c.policy.hidden = {64, 64};
    c.critic.hidden = {64, 64};
    c.batch_size = 64;
    c.replay.sequence_length = 5;
    c.replay.capacity = 1'000'000;
    c.replay.max_transition_use = 0;
    c.warmup_steps = 1000;
    c.mpo.epsilon_mean = 1e-2;
    c.mpo.epsilon_std = 1e-4;
    c.mpo.epsilon_discrete = 1e-2;
    c.mpo.target_update_period = 100;
    c.mpo.policy_optimizer.learning_rate = 1e-3;
    c.mpo.critic_optimizer.learning_rate = 1e-3;
    return c;
  }

  /// Throws ConfigError naming the first invalid field (e.g. "AgentConfig.batch_size = 0 ...").
  void validate() const {
    const std::string p = "AgentConfig";
    auto fail = [&](const std::string& f, double v, const char* range) {
      throw ConfigError(p + "." + f + " = " + std::to_string(v) + " is invalid; allowed: " + range);
    };
    mpo.validate(p + ".mpo");
    if (policy.hidden.empty()) throw ConfigError(p + ".policy.hidden is empty; allowed: at least one layer");
    for (Index h : policy.hidden)
      if (h < 1) fail("policy.hidden[]", static_cast<double>(h), ">= 1");
    if (critic.hidden.empty()) throw ConfigError(p + ".critic.hidden is empty; allowed: at least one layer");
    for (Index h : critic.hidden)
      if (h < 1) fail("critic.hidden[]", static_cast<double>(h), ">= 1");
    if (!(policy.init_std > policy.min_std)) fail("policy.init_std", policy.init_std, "> policy.min_std");
    if (!(policy.min_std >= 0)) fail("policy.min_std", policy.min_std, "[0, inf)");
    if (replay.sequence_length < 1) fail("replay.sequence_length", static_cast<double>(replay.sequence_length), ">= 1");
    if (replay.capacity < replay.sequence_length + 1)
      fail("replay.capacity", static_cast<double>(replay.capacity), ">= replay.sequence_length + 1");
    if (!(replay.max_transition_use >= 0)) fail("replay.max_transition_use", replay.max_transition_use, "[0, inf) (0: no cap)");
    if (batch_size < 1) fail("batch_size", static_cast<double>(batch_size), ">= 1");
    if (warmup_steps < 0) fail("warmup_steps", static_cast<double>(warmup_steps), ">= 0");
    if (!(updates_per_step > 0 && updates_per_step <= 1000)) fail("updates_per_step", updates_per_step, "(0, 1000]");
    if (actor_update_period < 1) fail("actor_update_period", static_cast<double>(actor_update_period), ">= 1");
    if (eval_every < 0) fail("eval_every", static_cast<double>(eval_every), ">= 0 (0: no periodic evaluation)");
    if (eval_episodes < 1) fail("eval_episodes", eval_episodes, ">= 1");
    if (!(progress_seconds >= 0)) fail("progress_seconds", progress_seconds, ">= 0 (0: silent)");
    if (checkpoint_every < 0) fail("checkpoint_every", static_cast<double>(checkpoint_every), ">= 0 (0: no checkpoints)");
    if (checkpoint_every > 0 && checkpoint_path.empty())
      throw ConfigError(p + ".checkpoint_path is empty while checkpoint_every = " + std::to_string(checkpoint_every));
  }
};

/// Calls v(name, field, run_only) for every AgentConfig field but the file paths (checkpoints
/// store the configuration with it). run_only marks the fields that only steer a run
/// (evaluation, progress, threading, checkpoint cadence), which a resumed run may change.
template <class C, class V>
  requires std::is_same_v<std::remove_const_t<C>, AgentConfig>
void visit_config_fields(C& c, V&& v) {
  auto adam = [&](const std::string& p, auto& a) {
    v(p + ".learning_rate", a.learning_rate, false);
    v(p + ".beta1", a.beta1, false);
    v(p + ".beta2", a.beta2, false);
    v(p + ".epsilon", a.epsilon, false);
  };
  auto& m = c.mpo;
  v(std::string("mpo.epsilon"), m.epsilon, false);
  v(std::string("mpo.epsilon_mean"), m.epsilon_mean, false);
  v(std::string("mpo.epsilon_std"), m.epsilon_std, false);
  v(std::string("mpo.epsilon_discrete"), m.epsilon_discrete, false);
  v(std::string("mpo.per_dim_constraints"), m.per_dim_constraints, false);
  v(std::string("mpo.action_samples"), m.action_samples, false);
  v(std::string("mpo.discount"), m.discount, false);
  v(std::string("mpo.retrace_lambda"), m.retrace_lambda, false);
  v(std::string("mpo.target_update_period"), m.target_update_period, false);
  v(std::string("mpo.init_temperature"), m.init_temperature, false);
  v(std::string("mpo.init_alpha_mean"), m.init_alpha_mean, false);
  v(std::string("mpo.init_alpha_std"), m.init_alpha_std, false);
  v(std::string("mpo.init_alpha_discrete"), m.init_alpha_discrete, false);
  v(std::string("mpo.dual_raw_min"), m.dual_raw_min, false);
  v(std::string("mpo.grad_clip"), m.grad_clip, false);
  adam("mpo.policy_optimizer", m.policy_optimizer);
  adam("mpo.critic_optimizer", m.critic_optimizer);
  adam("mpo.dual_optimizer", m.dual_optimizer);
  v(std::string("policy.hidden"), c.policy.hidden, false);
  v(std::string("policy.layer_norm_first"), c.policy.layer_norm_first, false);
  v(std::string("policy.init_std"), c.policy.init_std, false);
  v(std::string("policy.min_std"), c.policy.min_std, false);
  v(std::string("policy.head_init_scale"), c.policy.head_init_scale, false);
  v(std::string("policy.initial_probs"), c.policy.initial_probs, false);
  v(std::string("critic.hidden"), c.critic.hidden, false);
  v(std::string("critic.layer_norm_first"), c.critic.layer_norm_first, false);
  v(std::string("replay.capacity"), c.replay.capacity, false);
  v(std::string("replay.sequence_length"), c.replay.sequence_length, false);
  v(std::string("replay.max_transition_use"), c.replay.max_transition_use, false);
  v(std::string("batch_size"), c.batch_size, false);
  v(std::string("warmup_steps"), c.warmup_steps, false);
  v(std::string("updates_per_step"), c.updates_per_step, false);
  v(std::string("actor_update_period"), c.actor_update_period, false);
  v(std::string("eval_every"), c.eval_every, true);
  v(std::string("eval_episodes"), c.eval_episodes, true);
  v(std::string("threaded"), c.threaded, true);
  v(std::string("progress_seconds"), c.progress_seconds, true);
  v(std::string("checkpoint_every"), c.checkpoint_every, true);
}

}  // namespace hympo
