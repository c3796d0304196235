/// @file env.hpp
/// The `Environment` concept (dm_env style), `TimeStep`, `StepType`, `EnvSpec` and the checks
/// that keep bad observations and rewards out of replay.
///
/// ```
/// struct MyEnv {
///   using action_space = hympo::HybridSpace<hympo::Continuous<1>, hympo::Categorical<2>>;
///   hympo::EnvSpec spec() const;
///   hympo::TimeStep reset(hympo::Rng& rng);
///   hympo::TimeStep step(const hympo::Action<action_space>& a);
/// };
/// static_assert(hympo::Environment<MyEnv>);
/// ```
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "hympo/core/error.hpp"
#include "hympo/core/linkage.hpp"
#include "hympo/core/rng.hpp"
#include "hympo/core/types.hpp"
#include "hympo/spaces/action.hpp"
#include "hympo/spaces/concepts.hpp"
#include "hympo/spaces/spec.hpp"

namespace hympo {

enum class StepType { first, mid, last };

inline const char* to_string(StepType t) {
  switch (t) {
    case StepType::first:
      return "first";
    case StepType::mid:
      return "mid";
    case StepType::last:
      return "last";
  }
  return "?";
}

/// What reset() and step() return. `discount` is 0 at a true terminal (the episode ended
/// because of the state) and 1 everywhere else, including a time-limit cut (StepType::last
/// with discount 1: the learner bootstraps from the final observation).
///
/// `action_mask` (optional) says which categorical choices are valid at this observation:
/// one entry per choice of each categorical dimension in order (the logits' layout: a gear of
/// 5 then a gripper of 2 is 7 entries), nonzero valid, 0 invalid; empty, every choice is. The
/// agent then samples, learns and evaluates among the valid choices only, and replay keeps
/// the mask with the observation. A mask of another size, or one that leaves a dimension no
/// valid choice, is an EnvironmentError naming the step and the dimension.
struct TimeStep {
  StepType type = StepType::first;
  double reward = 0.0;    ///< reward of the transition into this observation (0 at first)
  double discount = 1.0;  ///< 0 at a true terminal, else 1
  VectorX observation;
  ChoiceMask action_mask{};  ///< the valid categorical choices here (empty: all)

  bool first() const { return type == StepType::first; }
  bool mid() const { return type == StepType::mid; }
  bool last() const { return type == StepType::last; }
};

/// Static facts about an environment: the SpaceSpec (observation size, continuous action
/// bounds, a name for error messages) and an optional categorical prior for the agent.
struct EnvSpec : SpaceSpec {
  /// Optional prior for the policy's categorical dims, one row per discrete dim (an empty row
  /// or no rows: uniform), e.g. ActOrRepeat's 95% "repeat". Used when the agent's
  /// PolicyConfig::initial_probs is empty.
  std::vector<std::vector<double>> initial_probs{};
};

namespace detail {
template <class E>
concept HasActionSpace = requires {
  typename E::action_space;
}
&&ActionSpace<typename E::action_space>;
template <class E>
concept HasSpec = requires(const E& e) {
  { e.spec() } -> std::convertible_to<EnvSpec>;
};
template <class E>
concept HasReset = requires(E& e, Rng& rng) {
  { e.reset(rng) } -> std::convertible_to<TimeStep>;
};
template <class E>
concept HasStep = HasActionSpace<E> && requires(E& e, const Action<typename E::action_space>& a) {
  { e.step(a) } -> std::convertible_to<TimeStep>;
};
}  // namespace detail

/// An environment hympo can train on (see the file comment).
template <class E>
concept Environment = detail::HasActionSpace<E> && detail::HasSpec<E> && detail::HasReset<E> && detail::HasStep<E>;

/// Fails compilation with one readable message per missing requirement; Agent<E> calls it.
template <class E>
constexpr bool check_environment() {
  static_assert(detail::HasActionSpace<E>,
                "hympo::Environment: the type needs `using action_space = hympo::HybridSpace<...>;` "
                "(or Continuous<N> / Categorical<K>)");
  static_assert(detail::HasSpec<E>, "hympo::Environment: the type needs `hympo::EnvSpec spec() const;`");
  static_assert(detail::HasReset<E>, "hympo::Environment: the type needs `hympo::TimeStep reset(hympo::Rng&);`");
  static_assert(detail::HasStep<E>,
                "hympo::Environment: the type needs `hympo::TimeStep step(const hympo::Action<action_space>&);`");
  return true;
}

/// Throws EnvironmentError when a time step is unusable: wrong observation size, NaN/inf in the
/// observation or reward, a discount outside [0, 1], or (expect_first) a reset that did not
/// return StepType::first. `step` is the environment step counter, for the message.
HYMPO_DEF void validate_timestep(const EnvSpec& spec, const TimeStep& ts, std::int64_t step, bool expect_first);

/// Throws EnvironmentError when `ts.action_mask` is not empty and is not a mask of the action
/// space whose categorical dimensions have `choices`: another size, or a dimension with every
/// choice masked (named, with its number of choices). `step` as in validate_timestep.
HYMPO_DEF void validate_action_mask(const EnvSpec& spec, std::span<const int> choices, const TimeStep& ts,
                                    std::int64_t step);

/// "4 + 2 = 6": the categorical choices per dimension and their sum (a mask's length), or "none"
/// for a space without a categorical dimension. The messages about masks use it.
HYMPO_DEF std::string choice_layout_text(std::span<const int> choices);

/// Throws ConfigError when `got` (an environment's spec) is not the spec an agent was made for
/// (`want`): another name, observation size or action bounds, e.g. a checkpoint of one task
/// resumed on another. `who` starts the message.
HYMPO_DEF void check_same_spec(const SpaceSpec& want, const SpaceSpec& got, const std::string& who);

namespace io {
inline void put_env_spec(Writer& w, const EnvSpec& s) {
  put_space_spec(w, s);
  detail::put_value(w, s.initial_probs);
}
inline EnvSpec get_env_spec(Reader& r) {
  EnvSpec s;
  get_space_spec(r, s);
  detail::get_value(r, s.initial_probs, "initial probabilities");
  return s;
}
}  // namespace io

#if HYMPO_HEADER_DEFINITIONS  // inline header-only, else compiled once in src/hympo_kernels.cpp (core/linkage.hpp)

HYMPO_DEF void validate_timestep(const EnvSpec& spec, const TimeStep& ts, std::int64_t step, bool expect_first) {
  auto fail = [&](const std::string& what) {
    throw EnvironmentError(spec.name + " at step " + std::to_string(step) + " (" + to_string(ts.type) + "): " + what);
  };
  if (expect_first && !ts.first()) fail(std::string("reset() must return StepType::first"));
  if (!expect_first && ts.first()) fail(std::string("step() returned StepType::first; only reset() may"));
  if (ts.observation.size() != spec.observation_dims)
    fail("observation has " + std::to_string(ts.observation.size()) + " entries, EnvSpec.observation_dims is " +
         std::to_string(spec.observation_dims));
  for (Index i = 0; i < ts.observation.size(); ++i)
    if (!std::isfinite(ts.observation(i)))
      fail("observation[" + std::to_string(i) + "] is " +
           hympo::detail::number_text(static_cast<double>(ts.observation(i))));
  if (!std::isfinite(ts.reward)) fail("reward is " + hympo::detail::number_text(ts.reward));
  // The replay stores rewards as float: beyond its range a finite reward would become inf there
  // and poison the learner (and every checkpoint saved after it).
  if (std::abs(ts.reward) > static_cast<double>(std::numeric_limits<float>::max()))
    fail("reward is " + hympo::detail::number_text(ts.reward) +
         ", beyond the float range that the replay stores (|reward| <= 3.40282e+38)");
  if (!(ts.discount >= 0.0 && ts.discount <= 1.0))
    fail("discount is " + hympo::detail::number_text(ts.discount) + ", allowed [0, 1]");
}

HYMPO_DEF std::string choice_layout_text(std::span<const int> choices) {
  if (choices.empty()) return "none";
  std::string layout;
  int logits = 0;
  for (const int k : choices) {
    layout += (layout.empty() ? "" : " + ") + std::to_string(k);
    logits += k;
  }
  return layout + " = " + std::to_string(logits);
}

HYMPO_DEF void validate_action_mask(const EnvSpec& spec, std::span<const int> choices, const TimeStep& ts,
                                    std::int64_t step) {
  const Index n = ts.action_mask.size();
  if (n == 0) return;
  auto fail = [&](const std::string& what) {
    throw EnvironmentError(spec.name + " at step " + std::to_string(step) + " (" + to_string(ts.type) +
                           "): action_mask " + what);
  };
  if (choices.empty()) fail("is given, but the action space has no categorical dimension");
  Index logits = 0;
  for (const int k : choices) logits += k;
  // This runs on every masked step: the layout text is built only when the check fails.
  if (n != logits)
    fail("has " + std::to_string(n) + " entries, the action space's categorical choices are " +
         choice_layout_text(choices) + " (one entry per choice, each dimension's in order)");
  Index at = 0;
  for (std::size_t j = 0; j < choices.size(); ++j) {
    bool any = false;
    for (int a = 0; a < choices[j]; ++a) any = any || ts.action_mask(at + a) != 0;
    if (!any)
      fail("masks every choice of categorical dimension " + std::to_string(j) + " (" + std::to_string(choices[j]) +
           " choices); a state needs a valid choice in each");
    at += choices[j];
  }
}

HYMPO_DEF void check_same_spec(const SpaceSpec& want, const SpaceSpec& got, const std::string& who) {
  auto fail = [&](const std::string& what) {
    throw ConfigError(who + " \"" + got.name + "\" does not match the agent's (made for \"" + want.name +
                      "\"): " + what);
  };
  if (got.name != want.name) fail("another name");
  if (got.observation_dims != want.observation_dims)
    fail("observation size " + std::to_string(got.observation_dims) + ", the agent's is " +
         std::to_string(want.observation_dims));
  if (got.action_low.size() != want.action_low.size() || got.action_high.size() != want.action_high.size() ||
      got.action_low != want.action_low || got.action_high != want.action_high)
    fail("other continuous action bounds");
  if (!got.action_choices.empty() && !want.action_choices.empty() && got.action_choices != want.action_choices)
    fail("other categorical action dimensions (EnvSpec.action_choices)");
}

#endif  // HYMPO_HEADER_DEFINITIONS

}  // namespace hympo
