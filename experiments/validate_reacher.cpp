// SPDX-License-Identifier: Apache-2.0
// Reacher variants of hympo_validate: continuous MPO; hybrid (the wrist discretized into 3
// bins, the shoulder continuous: with two dims, "the last two" of the paper would be all of
// them); fully discrete (3 bins each); action attention (one actuator at a time); act-or-repeat.
#include <tasks/box2d/reacher.hpp>
#include "validate.hpp"

namespace control {

namespace {
// The variant's environment stack, handed to f (training and --evaluate share it).
template <class F>
auto with_reacher(const std::string& name, const std::string& variant, F f) {
  if (variant == "continuous") return f(Reacher{});
  if (variant == "hybrid") return f(hympo::Discretize<Reacher, 3, 1>{Reacher{}});
  if (variant == "discrete") return f(hympo::Discretize<Reacher, 3>{Reacher{}});
  if (variant == "attention") return f(hympo::ActionAttention<Reacher>{Reacher{}});
  if (variant == "repeat") return f(hympo::ActOrRepeat<Reacher>{Reacher{}});
  throw hympo::ConfigError("hympo_validate: variant \"" + variant + "\" does not apply to " + name);
}
}  // namespace

RunResult run_reacher(const RunArgs& a) {
  return with_reacher(a.task, a.variant, [&a](auto env) { return run(std::move(env), a); });
}
Figures evaluate_reacher(const EvaluateArgs& e) {
  return with_reacher(e.task, e.variant, [&e](auto env) { return evaluate_env(std::move(env), e); });
}

}  // namespace control
