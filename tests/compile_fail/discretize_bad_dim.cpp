// expect: hympo::Discretize<E, K, Dims...>: each dim must be a distinct index
// SPDX-License-Identifier: Apache-2.0
#include <hympo/meta/discretize.hpp>

struct Env {
  using action_space = hympo::HybridSpace<hympo::Continuous<2>>;
  hympo::EnvSpec spec() const {
    hympo::EnvSpec s;
    s.observation_dims = 1;
    s.action_low = hympo::VectorX::Constant(2, -1);
    s.action_high = hympo::VectorX::Constant(2, 1);
    return s;
  }
  hympo::TimeStep reset(hympo::Rng&) { return {hympo::StepType::first, 0, 1, hympo::VectorX::Zero(1)}; }
  hympo::TimeStep step(const hympo::Action<action_space>&) {
    return {hympo::StepType::mid, 0, 1, hympo::VectorX::Zero(1)};
  }
};

#ifdef HYMPO_SHOULD_FAIL_TO_BUILD
using Wrapped = hympo::Discretize<Env, 3, 2>;  // Env has dims 0 and 1 only
#else
using Wrapped = hympo::Discretize<Env, 3, 1>;
#endif

int main() {
  Wrapped env{Env{}};
  return env.spec().observation_dims == 1 ? 0 : 1;
}
