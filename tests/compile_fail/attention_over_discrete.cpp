// expect: hympo::ActionAttention<E>: E must be purely continuous
// SPDX-License-Identifier: Apache-2.0
#include <hympo/meta/action_attention.hpp>

struct Env {
#ifdef HYMPO_SHOULD_FAIL_TO_BUILD
  using action_space = hympo::HybridSpace<hympo::Continuous<2>, hympo::Categorical<3>>;
#else
  using action_space = hympo::HybridSpace<hympo::Continuous<2>>;
#endif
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

int main() {
  hympo::ActionAttention<Env> env{Env{}};
  return env.spec().observation_dims == 1 ? 0 : 1;
}
