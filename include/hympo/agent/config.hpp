/// @file config.hpp
/// `AgentConfig`: everything an Agent needs (MPO step, networks, replay, schedule), validated
/// as a whole; `AgentConfig::small()` is the CPU preset for pendulum-sized tasks.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <string>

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
  }
};

}  // namespace hympo
