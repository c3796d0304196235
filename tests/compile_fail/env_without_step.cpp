// expect: hympo::Environment: the type needs `hympo::TimeStep step
// SPDX-License-Identifier: Apache-2.0
#include <hympo/agent/agent.hpp>

struct Env {
  using action_space = hympo::HybridSpace<hympo::Continuous<1>>;
  hympo::EnvSpec spec() const { return {}; }
  hympo::TimeStep reset(hympo::Rng&) { return {}; }
#ifndef HYMPO_SHOULD_FAIL_TO_BUILD
  hympo::TimeStep step(const hympo::Action<action_space>&) { return {}; }
#endif
};

int main() {
  Env env;
  hympo::Agent<Env> agent(env.spec(), hympo::AgentConfig::small(), 1);
  return 0;
}
