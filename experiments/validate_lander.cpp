// SPDX-License-Identifier: Apache-2.0
// Lunar-lander variants of hympo_validate: the natively hybrid agent (engine choice + throttle),
// argmax-MPO on it (4 continuous engine weights + throttle), and act-or-repeat.
#include <tasks/box2d/lunar_lander.hpp>
#include "validate.hpp"

namespace control {

namespace {
// The variant's environment stack, handed to f (training and --evaluate share it).
template <class F>
auto with_lander(const std::string& name, const std::string& variant, F f) {
  if (variant == "hybrid") return f(LunarLander{});
  if (variant == "argmax") return f(hympo::ArgmaxRelax<LunarLander>{LunarLander{}});
  if (variant == "repeat") return f(hympo::ActOrRepeat<LunarLander>{LunarLander{}});
  throw hympo::ConfigError("hympo_validate: variant \"" + variant + "\" does not apply to " + name);
}
}  // namespace

RunResult run_lander(const RunArgs& a) {
  return with_lander(a.task, a.variant, [&a](auto env) { return run(std::move(env), a); });
}
Figures evaluate_lander(const EvaluateArgs& e) {
  return with_lander(e.task, e.variant, [&e](auto env) { return evaluate_env(std::move(env), e); });
}

}  // namespace control
