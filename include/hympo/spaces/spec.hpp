/// @file spec.hpp
/// `SpaceSpec`: the runtime facts about a problem that a learner and a policy need besides the
/// action-space type: the observation size, the bounds of the continuous action dimensions and
/// a name for error messages. `EnvSpec` (env/) extends it with what only an agent uses.
///
/// Also here, because every user of a spec needs them: `validate_spec<Space>`, the checked
/// copy of an observation into a network input (`load_observation`), clipping to the bounds
/// (`clip_to_bounds`, which refuses a non-finite action), and the spec's binary form.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "hympo/core/error.hpp"
#include "hympo/core/serialize.hpp"
#include "hympo/core/types.hpp"
#include "hympo/spaces/action.hpp"
#include "hympo/spaces/concepts.hpp"
#include "hympo/spaces/hybrid.hpp"
#include "hympo/spaces/shape.hpp"

namespace hympo {

struct SpaceSpec {
  Index observation_dims = 0;
  VectorX action_low;   ///< one entry per continuous action dimension
  VectorX action_high;  ///< one entry per continuous action dimension
  std::string name = "environment";
  /// The choices of each categorical dimension, for a run-time-sized space (DynamicSpace, whose
  /// continuous dimensions are the bounds' size). A compile-time space needs none; when given,
  /// they must be its own.
  std::vector<int> action_choices{};
};

/// The action space's shape that `spec` describes: for DynamicSpace, the bounds' size and
/// `action_choices`; for a compile-time space its own, after checking that `action_choices` is
/// empty or the same. Throws ConfigError naming the spec's field.
template <ActionSpace Space>
ShapeOf<Space> space_shape(const SpaceSpec& spec) {
  if constexpr (is_dynamic_space<Space>) {
    if (spec.action_low.size() != spec.action_high.size())
      throw ConfigError(spec.name + ": EnvSpec.action_low/action_high have " + std::to_string(spec.action_low.size()) +
                        "/" + std::to_string(spec.action_high.size()) + " entries; allowed: the same number");
    try {
      return SpaceShape(static_cast<int>(spec.action_low.size()), spec.action_choices);
    } catch (const ConfigError& e) {
      throw ConfigError(spec.name + ": EnvSpec.action_choices and action_low/action_high: " + e.what());
    }
  } else {
    if (!spec.action_choices.empty() && !std::equal(spec.action_choices.begin(), spec.action_choices.end(),
                                                    Space::choices.begin(), Space::choices.end())) {
      std::string got;
      for (int k : spec.action_choices) got += (got.empty() ? "" : ",") + std::to_string(k);
      throw ConfigError(spec.name + ": EnvSpec.action_choices = {" + got + "} is invalid; allowed: empty, or " +
                        space_signature<Space>() + "'s choices");
    }
    return {};
  }
}

/// Checks a spec against the action space; throws ConfigError naming the field.
template <ActionSpace Space>
void validate_spec(const SpaceSpec& spec) {
  if (spec.observation_dims <= 0)
    detail::throw_invalid(spec.name + ": EnvSpec", "observation_dims", static_cast<double>(spec.observation_dims),
                          ">= 1");
  const Index dc = space_shape<Space>(spec).continuous();
  if (spec.action_low.size() != dc || spec.action_high.size() != dc)
    throw ConfigError(spec.name + ": EnvSpec.action_low/action_high have " + std::to_string(spec.action_low.size()) +
                      "/" + std::to_string(spec.action_high.size()) + " entries; allowed: " + std::to_string(dc) +
                      ", the action space's continuous dimensions");
  for (Index i = 0; i < dc; ++i)
    if (!(std::isfinite(spec.action_low(i)) && std::isfinite(spec.action_high(i)) &&
          spec.action_low(i) < spec.action_high(i)))
      throw ConfigError(spec.name + ": EnvSpec.action_low/action_high[" + std::to_string(i) + "] = [" +
                        hympo::detail::number_text(spec.action_low(i)) + ", " +
                        hympo::detail::number_text(spec.action_high(i)) + "] is invalid; allowed: finite, low < high");
}

/// Copies one observation into column 0 of `dst` (observation_dims x 1, already sized),
/// entry by entry (any Eigen vector, fixed or dynamic, of any scalar type). Throws
/// DimensionError for a wrong size and EnvironmentError for an entry that is NaN or infinite,
/// before or after the conversion to the network's scalar (1e300 is finite as a double and
/// infinite as a float), naming `who` and the entry: a bad sensor value must not become a
/// command.
template <class Obs, class Dst>
void load_observation(const SpaceSpec& spec, const char* who, const Obs& observation, Dst& dst) {
  detail::check_dim(who, "observation (size)", static_cast<long>(observation.size()),
                    static_cast<long>(spec.observation_dims));
  using T = typename Dst::Scalar;
  for (Index i = 0; i < spec.observation_dims; ++i) {
    const auto v = observation(i);
    const T t = static_cast<T>(v);
    if (!std::isfinite(static_cast<double>(v)) || !std::isfinite(static_cast<double>(t)))
      throw EnvironmentError(
          spec.name + ": " + who + ": observation[" + std::to_string(i) + "] is " +
          hympo::detail::number_text(static_cast<double>(v)) +
          (std::isfinite(static_cast<double>(v)) ? " (not finite in the network's scalar type)" : ""));
    dst(i, 0) = t;
  }
}

/// Clips the continuous part of an action to the spec's bounds (in place). A NaN entry is not
/// an action: NumericalError names `who` and the dimension (a policy whose parameters became
/// non-finite produces them; an environment must never receive one).
template <ActionSpace Space, class S>
void clip_to_bounds(const SpaceSpec& spec, Action<Space, S>& a, const char* who = "clip_to_bounds") {
  if constexpr (is_dynamic_space<Space>)
    detail::check_dim(who, "action (continuous)", static_cast<long>(a.continuous.size()),
                      static_cast<long>(spec.action_low.size()));
  for (Index i = 0; i < a.continuous.size(); ++i) {
    if (std::isnan(a.continuous(i)))
      throw NumericalError(spec.name + ": " + who + ": continuous action[" + std::to_string(i) +
                           "] is NaN (the policy's parameters or its input are not finite)");
    a.continuous(i) =
        std::min(std::max(a.continuous(i), static_cast<S>(spec.action_low(i))), static_cast<S>(spec.action_high(i)));
  }
}

namespace io {
inline void put_space_spec(Writer& w, const SpaceSpec& s) {
  w.str(s.name);
  w.put<std::int64_t>(s.observation_dims);
  w.matrix(s.action_low);
  w.matrix(s.action_high);
}

inline void get_space_spec(Reader& r, SpaceSpec& s) {
  s.name = r.str("environment name", 4096);
  s.observation_dims = r.get<std::int64_t>("observation size");
  if (s.observation_dims < 1 || s.observation_dims > (1 << 24)) r.fail("impossible observation size");
  r.matrix_resize(s.action_low, "action low bounds", 1 << 16);
  r.matrix_resize(s.action_high, "action high bounds", 1 << 16);
}
}  // namespace io

}  // namespace hympo
