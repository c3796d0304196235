// SPDX-License-Identifier: Apache-2.0
// AgentConfig <-> JSON for the examples (nlohmann-json). Reading is strict: an unknown key or
// a value of the wrong type is an error naming the key, so a typo in a config file never
// silently trains with defaults.
#pragma once

#include <hympo/hympo.hpp>
#include <nlohmann/json.hpp>

#include <fstream>
#include <string>
#include <vector>

namespace hympo_examples {

using nlohmann::json;

inline json adam_to_json(const hympo::nn::AdamConfig& a) {
  return {{"learning_rate", a.learning_rate}, {"beta1", a.beta1}, {"beta2", a.beta2}, {"epsilon", a.epsilon}};
}

inline json to_json(const hympo::AgentConfig& c) {
  const auto& m = c.mpo;
  json j;
  j["mpo"] = {{"epsilon", m.epsilon},
              {"epsilon_mean", m.epsilon_mean},
              {"epsilon_std", m.epsilon_std},
              {"epsilon_discrete", m.epsilon_discrete},
              {"per_dim_constraints", m.per_dim_constraints},
              {"action_samples", m.action_samples},
              {"discount", m.discount},
              {"retrace_lambda", m.retrace_lambda},
              {"target_update_period", m.target_update_period},
              {"init_temperature", m.init_temperature},
              {"init_alpha_mean", m.init_alpha_mean},
              {"init_alpha_std", m.init_alpha_std},
              {"init_alpha_discrete", m.init_alpha_discrete},
              {"dual_raw_min", m.dual_raw_min},
              {"grad_clip", m.grad_clip},
              {"policy_optimizer", adam_to_json(m.policy_optimizer)},
              {"critic_optimizer", adam_to_json(m.critic_optimizer)},
              {"dual_optimizer", adam_to_json(m.dual_optimizer)}};
  j["policy"] = {{"hidden", c.policy.hidden},
                 {"layer_norm_first", c.policy.layer_norm_first},
                 {"init_std", c.policy.init_std},
                 {"min_std", c.policy.min_std},
                 {"head_init_scale", c.policy.head_init_scale},
                 {"initial_probs", c.policy.initial_probs}};
  j["critic"] = {{"hidden", c.critic.hidden}, {"layer_norm_first", c.critic.layer_norm_first}};
  j["replay"] = {{"capacity", c.replay.capacity},
                 {"sequence_length", c.replay.sequence_length},
                 {"max_transition_use", c.replay.max_transition_use}};
  j["batch_size"] = c.batch_size;
  j["warmup_steps"] = c.warmup_steps;
  j["updates_per_step"] = c.updates_per_step;
  j["actor_update_period"] = c.actor_update_period;
  j["eval_every"] = c.eval_every;
  j["eval_episodes"] = c.eval_episodes;
  j["threaded"] = c.threaded;
  j["progress_seconds"] = c.progress_seconds;
  return j;
}

namespace detail {
template <class T>
void read(const json& j, const std::string& key, T& out) {
  try {
    out = j.get<T>();
  } catch (const json::exception& e) {
    throw hympo::ConfigError("config key \"" + key + "\": " + e.what());
  }
}
// Overlays the keys of `in` onto the JSON form of the current config, rejecting unknown keys.
inline void overlay(json& base, const json& in, const std::string& path) {
  if (!in.is_object()) throw hympo::ConfigError("config key \"" + path + "\" must be an object");
  for (auto it = in.begin(); it != in.end(); ++it) {
    const std::string key = path.empty() ? it.key() : path + "." + it.key();
    if (!base.contains(it.key())) throw hympo::ConfigError("config key \"" + key + "\" is not an AgentConfig field");
    json& b = base[it.key()];
    if (b.is_object() && !b.empty()) overlay(b, it.value(), key);
    else b = it.value();
  }
}
inline void read_adam(const json& j, const std::string& k, hympo::nn::AdamConfig& a) {
  read(j.at("learning_rate"), k + ".learning_rate", a.learning_rate);
  read(j.at("beta1"), k + ".beta1", a.beta1);
  read(j.at("beta2"), k + ".beta2", a.beta2);
  read(j.at("epsilon"), k + ".epsilon", a.epsilon);
}
}  // namespace detail

/// Returns `base` with the keys of `in` applied (strict), then validated.
inline hympo::AgentConfig from_json(const json& in, hympo::AgentConfig base) {
  using detail::read;
  json j = to_json(base);
  detail::overlay(j, in, "");
  hympo::AgentConfig c = base;
  const json& m = j["mpo"];
  read(m["epsilon"], "mpo.epsilon", c.mpo.epsilon);
  read(m["epsilon_mean"], "mpo.epsilon_mean", c.mpo.epsilon_mean);
  read(m["epsilon_std"], "mpo.epsilon_std", c.mpo.epsilon_std);
  read(m["epsilon_discrete"], "mpo.epsilon_discrete", c.mpo.epsilon_discrete);
  read(m["per_dim_constraints"], "mpo.per_dim_constraints", c.mpo.per_dim_constraints);
  read(m["action_samples"], "mpo.action_samples", c.mpo.action_samples);
  read(m["discount"], "mpo.discount", c.mpo.discount);
  read(m["retrace_lambda"], "mpo.retrace_lambda", c.mpo.retrace_lambda);
  read(m["target_update_period"], "mpo.target_update_period", c.mpo.target_update_period);
  read(m["init_temperature"], "mpo.init_temperature", c.mpo.init_temperature);
  read(m["init_alpha_mean"], "mpo.init_alpha_mean", c.mpo.init_alpha_mean);
  read(m["init_alpha_std"], "mpo.init_alpha_std", c.mpo.init_alpha_std);
  read(m["init_alpha_discrete"], "mpo.init_alpha_discrete", c.mpo.init_alpha_discrete);
  read(m["dual_raw_min"], "mpo.dual_raw_min", c.mpo.dual_raw_min);
  read(m["grad_clip"], "mpo.grad_clip", c.mpo.grad_clip);
  detail::read_adam(m["policy_optimizer"], "mpo.policy_optimizer", c.mpo.policy_optimizer);
  detail::read_adam(m["critic_optimizer"], "mpo.critic_optimizer", c.mpo.critic_optimizer);
  detail::read_adam(m["dual_optimizer"], "mpo.dual_optimizer", c.mpo.dual_optimizer);
  const json& p = j["policy"];
  read(p["hidden"], "policy.hidden", c.policy.hidden);
  read(p["layer_norm_first"], "policy.layer_norm_first", c.policy.layer_norm_first);
  read(p["init_std"], "policy.init_std", c.policy.init_std);
  read(p["min_std"], "policy.min_std", c.policy.min_std);
  read(p["head_init_scale"], "policy.head_init_scale", c.policy.head_init_scale);
  read(p["initial_probs"], "policy.initial_probs", c.policy.initial_probs);
  read(j["critic"]["hidden"], "critic.hidden", c.critic.hidden);
  read(j["critic"]["layer_norm_first"], "critic.layer_norm_first", c.critic.layer_norm_first);
  read(j["replay"]["capacity"], "replay.capacity", c.replay.capacity);
  read(j["replay"]["sequence_length"], "replay.sequence_length", c.replay.sequence_length);
  read(j["replay"]["max_transition_use"], "replay.max_transition_use", c.replay.max_transition_use);
  read(j["batch_size"], "batch_size", c.batch_size);
  read(j["warmup_steps"], "warmup_steps", c.warmup_steps);
  read(j["updates_per_step"], "updates_per_step", c.updates_per_step);
  read(j["actor_update_period"], "actor_update_period", c.actor_update_period);
  read(j["eval_every"], "eval_every", c.eval_every);
  read(j["eval_episodes"], "eval_episodes", c.eval_episodes);
  read(j["threaded"], "threaded", c.threaded);
  read(j["progress_seconds"], "progress_seconds", c.progress_seconds);
  c.validate();
  return c;
}

inline hympo::AgentConfig load_config(const std::string& path, const hympo::AgentConfig& base) {
  std::ifstream f(path);
  if (!f) throw hympo::ConfigError("--config: cannot open " + path);
  json in;
  try {
    in = json::parse(f);
  } catch (const json::exception& e) {
    throw hympo::ConfigError("--config " + path + ": " + e.what());
  }
  return from_json(in, base);
}

}  // namespace hympo_examples
