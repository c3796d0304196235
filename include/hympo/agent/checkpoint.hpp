/// @file checkpoint.hpp
/// An agent's checkpoint (docs/design.md section 7): everything needed to resume exactly, sealed as
/// kind "checkpoint" (format version 5; 3 and 4 still load; core/file.hpp), written atomically:
///   action-space signature, scalar size, the EnvSpec, the AgentConfig field by field with
///   names (visit_fields), the learner (networks, targets, Adam states, duals, RNG,
///   counters), the acting and evaluation policies, the replay contents (with the action
///   masks the environment gave), the rate limiter,
///   the observation normalizer's statistics,
///   the four RNG streams (env, actor, evaluation, replay sampling) and the run state (env
///   steps, episodes, the last returns, the update budget, the latest evaluation).
/// The run options (TrainOptions) are not stored: a resumed run brings its own.
///
/// Loading checks the bytes against what the rest of the file declares before allocating:
/// the networks' parameters must fit in the file, the replay's storage must be allocatable.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "hympo/agent/config.hpp"
#include "hympo/agent/core.hpp"
#include "hympo/core/error.hpp"
#include "hympo/core/file.hpp"
#include "hympo/core/serialize.hpp"
#include "hympo/env/env.hpp"

namespace hympo {

/// The checkpoint's bytes (sealed).
template <class Env>
std::string checkpoint_bytes(const AgentCore<Env>& a) {
  io::Writer w;
  w.str(a.learner.shape().signature());  // DynamicSpace: its shape, read back at load
  w.template put<std::uint32_t>(sizeof(Scalar));
  io::put_env_spec(w, a.spec);
  io::put_config(w, a.cfg);
  a.learner.save_state(w);
  w.matrix(a.actor.policy().params().value);
  w.matrix(a.act_policy.params().value);
  a.replay.save_state(w);
  a.limiter.save_state(w);
  a.norm.save_state(w);
  for (const Rng* g : {&a.actor.env_rng(), &a.actor.rng(), &a.eval_rng, &a.sample_rng}) io::put_rng(w, *g);
  a.run.save_state(w);
  return io::seal(io::Kind::checkpoint, w.data());
}

/// Atomic: on failure IoError is thrown and an existing file at `path` is left as it was.
template <class Env>
void save_checkpoint(const AgentCore<Env>& a, const std::string& path) {
  io::atomic_write(path, checkpoint_bytes(a));
}

/// An agent's state from a checkpoint's bytes (`name` in messages). Throws CheckpointError
/// when the file is truncated, corrupt, of another format version, for another action space
/// or scalar type, or inconsistent.
template <class Env>
AgentCore<Env> load_checkpoint(std::string_view bytes, const std::string& name) {
  using Space = typename Env::action_space;
  using S = Scalar;
  std::uint32_t version = 0;
  io::Reader r(io::unseal(bytes, io::Kind::checkpoint, name, &version), "checkpoint " + name);
  const std::string sig = r.str("action space signature", 1 << 20);
  SpaceShape file_shape;  // DynamicSpace: the shape the file declares
  if constexpr (is_dynamic_space<Space>) {
    try {
      file_shape = SpaceShape::parse(sig);
    } catch (const ConfigError& e) {
      r.fail(e.what());
    }
  } else if (sig != space_signature<Space>()) {
    r.fail("was written for action space \"" + sig + "\", this agent's is \"" + space_signature<Space>() + "\"");
  }
  if (r.template get<std::uint32_t>("scalar size") != sizeof(S)) r.fail("was written with another scalar type");
  EnvSpec spec = io::get_env_spec(r);
  // DynamicSpace: from the signature (the spec's binary form has none)
  spec.action_choices.assign(file_shape.choice_list().begin(), file_shape.choice_list().end());
  const AgentConfig cfg = io::get_config(r, version);
  try {
    cfg.validate();
    validate_spec<Space>(spec);
  } catch (const ConfigError& e) {
    r.fail(std::string("holds an invalid configuration: ") + e.what());
  }
  if constexpr (is_dynamic_space<Space>) {
    if (file_shape.continuous() != spec.action_low.size())
      r.fail("declares action space \"" + sig + "\" and " + std::to_string(spec.action_low.size()) +
             " continuous action bounds");
  }
  const double obs = static_cast<double>(spec.observation_dims);
  const auto shape = space_shape<Space>(spec);
  const double dc = shape.continuous(), l = shape.logits();
  const auto weights = io::network_weights(obs, dc, l, cfg.policy.hidden, cfg.critic.hidden);
  r.need(sizeof(S) * (weights.policy + weights.critic), "the networks' parameters");
  AgentCore<Env> a = [&] {
    try {
      return AgentCore<Env>(spec, cfg, 0);
    } catch (const ConfigError& e) {
      r.fail(e.what());
    }
  }();
  a.learner.load_state(r);
  r.matrix(a.actor.policy().params().value, "actor policy parameters");
  r.matrix(a.act_policy.params().value, "evaluation policy parameters");
  // A forged NaN loaded silently and failed only at the first action (policy files refuse it).
  if (!a.learner.policy().params().value.allFinite() || !a.learner.critic().params().value.allFinite() ||
      !a.actor.policy().params().value.allFinite() || !a.act_policy.params().value.allFinite())
    r.fail("holds non-finite network parameters");
  a.replay.load_state(r, version);
  a.limiter.load_state(r);
  a.norm.load_state(r);
  a.refresh_eval_statistics();
  for (Rng* g : {&a.actor.env_rng(), &a.actor.rng(), &a.eval_rng, &a.sample_rng}) io::get_rng(r, *g);
  a.run.load_state(r);
  r.expect_end();
  return a;
}

}  // namespace hympo
