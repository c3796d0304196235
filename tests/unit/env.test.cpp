// SPDX-License-Identifier: Apache-2.0
// The Environment concept, TimeStep conventions and the checks that keep bad data out of replay.
#include <catch2/catch.hpp>

#include <hympo/env/env.hpp>

#include <limits>

#include "toy_envs.hpp"

using namespace hympo;

namespace {
struct NoStep {
  using action_space = HybridSpace<Continuous<1>>;
  EnvSpec spec() const { return {}; }
  TimeStep reset(Rng&) { return {}; }
};
struct NoSpace {
  EnvSpec spec() const { return {}; }
};
}  // namespace

TEST_CASE("Environment concept: satisfied by the toy tasks, not by incomplete types", "[env]") {
  STATIC_REQUIRE(Environment<toy::PointMass>);
  STATIC_REQUIRE(Environment<toy::Faulty>);
  STATIC_REQUIRE_FALSE(Environment<NoStep>);
  STATIC_REQUIRE_FALSE(Environment<NoSpace>);
  STATIC_REQUIRE_FALSE(Environment<int>);
}

TEST_CASE("validate_timestep names the environment, the step and the problem", "[env]") {
  const EnvSpec spec = toy::Faulty{}.spec();
  TimeStep ok{StepType::mid, 1.0, 1.0, VectorX::Zero(2)};
  CHECK_NOTHROW(validate_timestep(spec, ok, 5, false));
  TimeStep nan_obs = ok;
  nan_obs.observation(1) = std::numeric_limits<float>::quiet_NaN();
  CHECK_THROWS_WITH(validate_timestep(spec, nan_obs, 7, false),
                    Catch::Contains("faulty-env at step 7") && Catch::Contains("observation[1] is nan"));
  TimeStep inf_reward = ok;
  inf_reward.reward = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(validate_timestep(spec, inf_reward, 8, false), Catch::Contains("reward is inf"));
  TimeStep huge_reward = ok;  // finite in double, inf in the float replay
  huge_reward.reward = -1e300;
  CHECK_THROWS_WITH(validate_timestep(spec, huge_reward, 8, false),
                    Catch::Contains("reward is -1e+300, beyond the float range that the replay stores"));
  huge_reward.reward = 1e38;  // within it
  CHECK_NOTHROW(validate_timestep(spec, huge_reward, 8, false));
  TimeStep wrong = ok;
  wrong.observation = VectorX::Zero(3);
  CHECK_THROWS_WITH(validate_timestep(spec, wrong, 9, false),
                    Catch::Contains("observation has 3 entries, EnvSpec.observation_dims is 2"));
  TimeStep bad_discount = ok;
  bad_discount.discount = 2;
  CHECK_THROWS_AS(validate_timestep(spec, bad_discount, 1, false), EnvironmentError);
  CHECK_THROWS_WITH(validate_timestep(spec, ok, 0, true), Catch::Contains("reset() must return StepType::first"));
}

TEST_CASE("validate_spec checks sizes and bounds against the action space", "[env]") {
  using Space = HybridSpace<Continuous<2>, Categorical<2>>;
  EnvSpec s;
  s.name = "arm";
  s.observation_dims = 4;
  s.action_low = VectorX::Constant(2, -1.0f);
  s.action_high = VectorX::Constant(2, 1.0f);
  CHECK_NOTHROW(validate_spec<Space>(s));
  EnvSpec one = s;
  one.action_low = VectorX::Constant(1, -1.0f);
  CHECK_THROWS_WITH(validate_spec<Space>(one),
                    Catch::Equals("arm: EnvSpec.action_low/action_high have 1/2 entries; allowed: 2, the action "
                                  "space's continuous dimensions"));
  EnvSpec inverted = s;
  inverted.action_low(1) = 2.0f;
  CHECK_THROWS_WITH(
      validate_spec<Space>(inverted),
      Catch::Equals("arm: EnvSpec.action_low/action_high[1] = [2, 1] is invalid; allowed: finite, low < high"));
  EnvSpec no_obs = s;
  no_obs.observation_dims = 0;
  CHECK_THROWS_WITH(validate_spec<Space>(no_obs),
                    Catch::Equals("arm: EnvSpec.observation_dims = 0 is invalid; allowed: >= 1"));
}

TEST_CASE("clip_to_bounds clips only the continuous part", "[env]") {
  using Space = HybridSpace<Continuous<2>, Categorical<3>>;
  EnvSpec s;
  s.observation_dims = 1;
  s.action_low = VectorX::Constant(2, -1.0f);
  s.action_high = VectorX::Constant(2, 0.5f);
  Action<Space> a;
  a.continuous << 3.0f, -4.0f;
  a.discrete[0] = 2;
  clip_to_bounds(s, a);
  CHECK(a.continuous(0) == 0.5f);
  CHECK(a.continuous(1) == -1.0f);
  CHECK(a.discrete[0] == 2);
}
