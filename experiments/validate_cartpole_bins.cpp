// SPDX-License-Identifier: Apache-2.0
// Cartpole bin sweep of hympo_validate: Hybrid MPO with Discretize<Cartpole, K>, K in 3, 11, 21, 61.
#include <tasks/box2d/cartpole.hpp>
#include "validate.hpp"

namespace control {

namespace {
// The variant's environment stack, handed to f (training and --evaluate share it).
template <class F>
auto with_cartpole_bins(const std::string& name, const std::string& variant, F f) {
  const Cartpole::Task task = name == "cartpole-balance" ? Cartpole::Task::balance : Cartpole::Task::swingup;
  if (variant == "bins3") return f(hympo::Discretize<Cartpole, 3>{Cartpole(task)});
  if (variant == "bins11") return f(hympo::Discretize<Cartpole, 11>{Cartpole(task)});
  if (variant == "bins21") return f(hympo::Discretize<Cartpole, 21>{Cartpole(task)});
  if (variant == "bins61") return f(hympo::Discretize<Cartpole, 61>{Cartpole(task)});
  throw hympo::ConfigError("hympo_validate: variant \"" + variant + "\" does not apply to " + name);
}
}  // namespace

RunResult run_cartpole_bins(const RunArgs& a) {
  return with_cartpole_bins(a.task, a.variant, [&a](auto env) { return run(std::move(env), a); });
}
Figures evaluate_cartpole_bins(const EvaluateArgs& e) {
  return with_cartpole_bins(e.task, e.variant, [&e](auto env) { return evaluate_env(std::move(env), e); });
}

}  // namespace control
