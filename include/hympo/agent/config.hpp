/// @file config.hpp
/// `AgentConfig`: what an agent learns with (MPO step, networks, replay, update schedule);
/// it is saved in every checkpoint and a resumed run must use the same. How a run is driven
/// (evaluation, progress, threads, files) is `TrainOptions` (options.hpp), never saved.
///
/// `visit_fields` is the one list of the fields, with their names: the checkpoint's binary
/// form, the examples' JSON `--config` files and `first_difference` all walk it, so a new
/// field is written here once.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

#include "hympo/core/error.hpp"
#include "hympo/core/field.hpp"
#include "hympo/core/file.hpp"
#include "hympo/core/linkage.hpp"
#include "hympo/core/serialize.hpp"
#include "hympo/core/types.hpp"
#include "hympo/mpo/config.hpp"
#include "hympo/networks/policy_network.hpp"
#include "hympo/networks/q_network.hpp"
#include "hympo/replay/config.hpp"

namespace hympo {

struct AgentConfig {
  MpoConfig mpo{};
  PolicyConfig policy{};
  QConfig critic{};
  ReplayConfig replay{};
  Index batch_size = 512;                ///< sequences per learner step (512 x T=6 = the paper's 3072 transitions)
  std::int64_t warmup_steps = 10'000;    ///< env steps before the first learner step
  double updates_per_step = 1.0;         ///< learner steps per env step after warm-up (may be fractional)
  std::int64_t actor_update_period = 1;  ///< learner steps between refreshes of the acting policy
  /// Running mean/std normalisation of observations (ObservationNormalizer), updated from the
  /// acting stream; the networks see clip((o - mean) / std, +-normalization_clip). Saved in
  /// checkpoints and policy files. Off by default (the paper does not use it).
  bool normalize_observations = false;
  double normalization_clip = 10.0;
  /// The probability that the actor takes a uniform random action instead of its policy's
  /// sample: each continuous dimension uniform within its bounds, each categorical dimension
  /// uniform among its valid choices (Actor, actor.hpp). The behaviour log-prob stored is the
  /// mixture's, so Retrace corrects for it; evaluation never explores. 0 (the default, and the
  /// paper's) is the policy alone. Not in the paper: it is the epsilon-uniform exploration of
  /// the parameterised-action literature (MP-DQN draws uniform parameters with its epsilon).
  double uniform_exploration = 0.0;
  /// A linear schedule for it (MP-DQN's epsilon decay, there per episode: 1 to 0.01 over 1,000
  /// episodes on Goal). With uniform_exploration_steps = D > 0 the probability is
  /// uniform_exploration_initial at env step 0 and moves linearly to uniform_exploration at step
  /// D, then stays there; the step is the actor's count (the agent's env steps, warm-up
  /// included, so a resumed run continues the schedule; each MPI actor counts its own). D = 0
  /// (the default): uniform_exploration throughout.
  double uniform_exploration_initial = 0.0;
  std::int64_t uniform_exploration_steps = 0;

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

  /// The rules of AgentConfig's own fields (core/field.hpp); the parts' are in MpoConfig,
  /// AdamConfig, PolicyConfig, QConfig and ReplayConfig.
  static constexpr FieldRule rules[] = {
      {.name = "batch_size",
       .lo = 1,
       .hi = 1 << 24,
       .allowed = "[1, 2^24]",
       .meaning = "sequences per learner step (the paper's 512 sequences of 6 are 3072 transitions)"},
      {.name = "warmup_steps",
       .lo = 0,
       .allowed = ">= 0",
       .meaning = "env steps of acting before the first learner step"},
      {.name = "updates_per_step",
       .lo = 0,
       .hi = 1000,
       .lo_open = true,
       .allowed = "(0, 1000]",
       .meaning = "learner steps per env step after warm-up (may be fractional: 0.25 is one every 4 steps)"},
      {.name = "actor_update_period",
       .lo = 1,
       .allowed = ">= 1",
       .meaning = "learner steps between refreshes of the acting policy's parameters"},
      {.name = "normalize_observations",
       .lo = 0,
       .hi = 1,
       .allowed = "true or false",
       .meaning = "running mean/std normalisation of observations, learned from the acting stream and saved "
                  "with the policy (not in the paper)"},
      {.name = "normalization_clip",
       .lo = 0,
       .lo_open = true,
       .hi_open = true,
       .allowed = "(0, inf)",
       .meaning = "normalised observations are clipped to +-this"},
      {.name = "uniform_exploration",
       .lo = 0,
       .hi = 1,
       .hi_open = true,
       .allowed = "[0, 1)",
       .meaning = "probability of a uniform random action instead of the policy's sample while training (continuous "
                  "dimensions within their bounds, categorical among the valid choices); Retrace corrects for it "
                  "(not in the paper)"},
      {.name = "uniform_exploration_initial",
       .lo = 0,
       .hi = 1,
       .allowed = "[0, 1]",
       .meaning = "the probability of a uniform action at env step 0 when uniform_exploration_steps > 0; it moves "
                  "linearly to uniform_exploration at that step (MP-DQN's epsilon schedule)"},
      {.name = "uniform_exploration_steps",
       .lo = 0,
       .allowed = ">= 0",
       .meaning = "env steps over which the uniform-action probability moves from uniform_exploration_initial to "
                  "uniform_exploration (0: no schedule)"},
  };

  /// The rule of a field by its dotted name as visit_fields gives it ("mpo.epsilon",
  /// "mpo.policy_optimizer.beta1", "batch_size"), or nullptr.
  static const FieldRule* field_rule(std::string_view dotted);

  /// Throws ConfigError naming the first invalid field (e.g. "AgentConfig.batch_size = 0 ...").
  void validate() const;
};

#if HYMPO_HEADER_DEFINITIONS  // inline header-only, else compiled once in src/hympo_kernels.cpp (core/linkage.hpp)

HYMPO_DEF void AgentConfig::validate() const {
  const std::string p = "AgentConfig";
  mpo.validate(p + ".mpo");
  policy.validate(p + ".policy");
  critic.validate(p + ".critic");
  replay.validate(p + ".replay");
  const detail::FieldCheck check(p, rules);
  check("batch_size", static_cast<double>(batch_size));
  check("warmup_steps", static_cast<double>(warmup_steps));
  check("updates_per_step", updates_per_step);
  check("actor_update_period", static_cast<double>(actor_update_period));
  check("normalization_clip", normalization_clip);
  check("uniform_exploration", uniform_exploration);
  check("uniform_exploration_initial", uniform_exploration_initial);
  check("uniform_exploration_steps", static_cast<double>(uniform_exploration_steps));
}

HYMPO_DEF const FieldRule* AgentConfig::field_rule(std::string_view dotted) {
  const std::size_t dot = dotted.rfind('.');
  const std::string_view part = dot == std::string_view::npos ? std::string_view{} : dotted.substr(0, dot);
  const std::string_view name = dot == std::string_view::npos ? dotted : dotted.substr(dot + 1);
  std::span<const FieldRule> table;
  if (part.empty())
    table = rules;
  else if (part == "mpo")
    table = MpoConfig::rules;
  else if (part == "mpo.policy_optimizer" || part == "mpo.critic_optimizer" || part == "mpo.dual_optimizer")
    table = nn::AdamConfig::rules;
  else if (part == "policy")
    table = PolicyConfig::rules;
  else if (part == "critic")
    table = QConfig::rules;
  else if (part == "replay")
    table = ReplayConfig::rules;
  else
    return nullptr;
  return detail::find_rule(table, name);
}

#endif  // HYMPO_HEADER_DEFINITIONS

/// Calls v(name, field) for every AgentConfig field, in the checkpoint's order; names are
/// dotted paths ("mpo.epsilon", "policy.hidden", "batch_size").
template <class C, class V>
requires std::is_same_v<std::remove_const_t<C>, AgentConfig>
void visit_fields(C& c, V&& v) {
  auto adam = [&](const std::string& p, auto& a) {
    v(p + ".learning_rate", a.learning_rate);
    v(p + ".beta1", a.beta1);
    v(p + ".beta2", a.beta2);
    v(p + ".epsilon", a.epsilon);
  };
  auto& m = c.mpo;
  v(std::string("mpo.epsilon"), m.epsilon);
  v(std::string("mpo.epsilon_mean"), m.epsilon_mean);
  v(std::string("mpo.epsilon_std"), m.epsilon_std);
  v(std::string("mpo.epsilon_discrete"), m.epsilon_discrete);
  v(std::string("mpo.per_dim_constraints"), m.per_dim_constraints);
  v(std::string("mpo.action_samples"), m.action_samples);
  v(std::string("mpo.discount"), m.discount);
  v(std::string("mpo.retrace_lambda"), m.retrace_lambda);
  v(std::string("mpo.target_update_period"), m.target_update_period);
  v(std::string("mpo.init_temperature"), m.init_temperature);
  v(std::string("mpo.init_alpha_mean"), m.init_alpha_mean);
  v(std::string("mpo.init_alpha_std"), m.init_alpha_std);
  v(std::string("mpo.init_alpha_discrete"), m.init_alpha_discrete);
  v(std::string("mpo.dual_raw_min"), m.dual_raw_min);
  v(std::string("mpo.grad_clip"), m.grad_clip);
  v(std::string("mpo.action_penalty"), m.action_penalty);
  v(std::string("mpo.epsilon_penalty"), m.epsilon_penalty);
  v(std::string("mpo.exact_discrete_limit"), m.exact_discrete_limit);
  adam("mpo.policy_optimizer", m.policy_optimizer);
  adam("mpo.critic_optimizer", m.critic_optimizer);
  adam("mpo.dual_optimizer", m.dual_optimizer);
  v(std::string("policy.hidden"), c.policy.hidden);
  v(std::string("policy.layer_norm_first"), c.policy.layer_norm_first);
  v(std::string("policy.init_std"), c.policy.init_std);
  v(std::string("policy.min_std"), c.policy.min_std);
  v(std::string("policy.head_init_scale"), c.policy.head_init_scale);
  v(std::string("policy.initial_probs"), c.policy.initial_probs);
  v(std::string("critic.hidden"), c.critic.hidden);
  v(std::string("critic.layer_norm_first"), c.critic.layer_norm_first);
  v(std::string("replay.capacity"), c.replay.capacity);
  v(std::string("replay.sequence_length"), c.replay.sequence_length);
  v(std::string("replay.max_transition_use"), c.replay.max_transition_use);
  v(std::string("batch_size"), c.batch_size);
  v(std::string("warmup_steps"), c.warmup_steps);
  v(std::string("updates_per_step"), c.updates_per_step);
  v(std::string("actor_update_period"), c.actor_update_period);
  v(std::string("normalize_observations"), c.normalize_observations);
  v(std::string("normalization_clip"), c.normalization_clip);
  v(std::string("uniform_exploration"), c.uniform_exploration);                  // checkpoint format 5 on
  v(std::string("uniform_exploration_initial"), c.uniform_exploration_initial);  // format 6 on
  v(std::string("uniform_exploration_steps"), c.uniform_exploration_steps);      // format 6 on
}

/// The checkpoint format version that added a field (absent: version 3's fields); a file of an
/// older version does not hold it, and loading leaves its default.
inline std::uint32_t config_field_since(std::string_view name) {
  if (name == "uniform_exploration") return 5u;
  if (name == "uniform_exploration_initial" || name == "uniform_exploration_steps") return 6u;
  return 3u;
}

namespace io {
HYMPO_DEF void put_config(Writer& w, const AgentConfig& c);

/// `version`: the checkpoint's format version (the fields it holds: config_field_since); the
/// default is the current format, as put_config writes it.
HYMPO_DEF AgentConfig get_config(Reader& r, std::uint32_t version = format_version(Kind::checkpoint));
}  // namespace io

/// The name of the first field in which `a` and `b` differ (bit for bit), or "" when none.
HYMPO_DEF std::string first_difference(const AgentConfig& a, const AgentConfig& b);

#if HYMPO_HEADER_DEFINITIONS  // inline header-only, else compiled once in src/hympo_kernels.cpp (core/linkage.hpp)

HYMPO_DEF void io::put_config(Writer& w, const AgentConfig& c) {
  visit_fields(c, [&](const std::string& name, const auto& x) {
    w.str(name);
    detail::put_value(w, x);
  });
}

HYMPO_DEF AgentConfig io::get_config(Reader& r, std::uint32_t version) {
  AgentConfig c;
  visit_fields(c, [&](const std::string& name, auto& x) {
    if (config_field_since(name) > version) return;  // not in this file: the default
    const std::string got = r.str("configuration field name", 256);
    if (got != name)
      r.fail("configuration field \"" + got + "\" where \"" + name + "\" was expected (another hympo version?)");
    detail::get_value(r, x, name.c_str());
  });
  return c;
}

HYMPO_DEF std::string first_difference(const AgentConfig& a, const AgentConfig& b) {
  std::vector<std::string> va;
  visit_fields(a, [&](const std::string&, const auto& x) {
    io::Writer one;
    io::detail::put_value(one, x);
    va.push_back(one.data());
  });
  std::size_t k = 0;
  std::string name;
  visit_fields(b, [&](const std::string& n, const auto& x) {
    io::Writer one;
    io::detail::put_value(one, x);
    if (name.empty() && one.data() != va[k]) name = n;
    ++k;
  });
  return name;
}

#endif  // HYMPO_HEADER_DEFINITIONS

}  // namespace hympo
