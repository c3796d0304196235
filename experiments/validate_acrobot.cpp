// SPDX-License-Identifier: Apache-2.0
// Acrobot swing-up variants of hympo_validate: continuous MPO, fully discrete (3 bins),
// act-or-repeat. One actuator: no hybrid split, no attention.
#include <tasks/box2d/acrobot.hpp>
#include "validate.hpp"

namespace control {

namespace {
// The variant's environment stack, handed to f (training and --evaluate share it).
template <class F>
auto with_acrobot(const std::string& name, const std::string& variant, F f) {
  if (variant == "continuous") return f(Acrobot{});
  if (variant == "discrete" || variant == "hybrid") return f(hympo::Discretize<Acrobot, 3>{Acrobot{}});
  if (variant == "repeat") return f(hympo::ActOrRepeat<Acrobot>{Acrobot{}});
  throw hympo::ConfigError("hympo_validate: variant \"" + variant + "\" does not apply to " + name);
}
}  // namespace

RunResult run_acrobot(const RunArgs& a) {
  return with_acrobot(a.task, a.variant, [&a](auto env) { return run(std::move(env), a); });
}
Figures evaluate_acrobot(const EvaluateArgs& e) {
  return with_acrobot(e.task, e.variant, [&e](auto env) { return evaluate_env(std::move(env), e); });
}

}  // namespace control
