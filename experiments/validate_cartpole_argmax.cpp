// SPDX-License-Identifier: Apache-2.0
// Cartpole argmax-MPO of hympo_validate: continuous MPO on K weights per discretized dim,
// the environment applying the argmax (ArgmaxRelax<Discretize<Cartpole, K>>), K in 3, 11, 21, 61.
#include <tasks/box2d/cartpole.hpp>
#include "validate.hpp"

namespace control {

namespace {
// The variant's environment stack, handed to f (training and --evaluate share it).
template <class F>
auto with_cartpole_argmax(const std::string& name, const std::string& variant, F f) {
  const Cartpole::Task task = name == "cartpole-balance" ? Cartpole::Task::balance : Cartpole::Task::swingup;
  using hympo::ArgmaxRelax, hympo::Discretize;
  if (variant == "argmax3") return f(ArgmaxRelax<Discretize<Cartpole, 3>>{Discretize<Cartpole, 3>{Cartpole(task)}});
  if (variant == "argmax11") return f(ArgmaxRelax<Discretize<Cartpole, 11>>{Discretize<Cartpole, 11>{Cartpole(task)}});
  if (variant == "argmax21") return f(ArgmaxRelax<Discretize<Cartpole, 21>>{Discretize<Cartpole, 21>{Cartpole(task)}});
  if (variant == "argmax61") return f(ArgmaxRelax<Discretize<Cartpole, 61>>{Discretize<Cartpole, 61>{Cartpole(task)}});
  throw hympo::ConfigError("hympo_validate: variant \"" + variant + "\" does not apply to " + name);
}
}  // namespace

RunResult run_cartpole_argmax(const RunArgs& a) {
  return with_cartpole_argmax(a.task, a.variant, [&a](auto env) { return run(std::move(env), a); });
}
Figures evaluate_cartpole_argmax(const EvaluateArgs& e) {
  return with_cartpole_argmax(e.task, e.variant, [&e](auto env) { return evaluate_env(std::move(env), e); });
}

}  // namespace control
