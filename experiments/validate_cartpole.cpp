// SPDX-License-Identifier: Apache-2.0
// Cartpole variants of hympo_validate: continuous MPO, fully discrete (3 bins), act-or-repeat.
// Cartpole has one actuator, so "hybrid" (the paper discretizes the last two of several dims)
// is the fully discrete agent here, and action attention does not apply.
#include <tasks/box2d/cartpole.hpp>
#include "validate.hpp"

namespace control {

namespace {
// The variant's environment stack, handed to f (training and --evaluate share it).
template <class F>
auto with_cartpole(const std::string& name, const std::string& variant, F f) {
  const Cartpole::Task task = name == "cartpole-balance" ? Cartpole::Task::balance : Cartpole::Task::swingup;
  if (variant == "continuous") return f(Cartpole(task));
  if (variant == "discrete" || variant == "hybrid") return f(hympo::Discretize<Cartpole, 3>{Cartpole(task)});
  if (variant == "repeat") return f(hympo::ActOrRepeat<Cartpole>{Cartpole(task)});
  throw hympo::ConfigError("hympo_validate: variant \"" + variant + "\" does not apply to " + name);
}
}  // namespace

RunResult run_cartpole(const RunArgs& a) {
  return with_cartpole(a.task, a.variant, [&a](auto env) { return run(std::move(env), a); });
}
Figures evaluate_cartpole(const EvaluateArgs& e) {
  return with_cartpole(e.task, e.variant, [&e](auto env) { return evaluate_env(std::move(env), e); });
}

}  // namespace control
