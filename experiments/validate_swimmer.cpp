// SPDX-License-Identifier: Apache-2.0
// Swimmer6 variants of hympo_validate: continuous MPO on the 5 joint motors; hybrid (the last
// two motors discretized into 3 bins, the paper's split); action attention (one motor at a
// time, the paper's section 5.3.4: "the agent's action attention travels in wave form through
// the body"); act-or-repeat.
#include <tasks/box2d/swimmer.hpp>
#include "validate.hpp"

namespace control {

namespace {
// The variant's environment stack, handed to f (training and --evaluate share it).
template <class F>
auto with_swimmer(const std::string& name, const std::string& variant, F f) {
  if (variant == "continuous") return f(Swimmer6{});
  if (variant == "hybrid") return f(hympo::Discretize<Swimmer6, 3, 3, 4>{Swimmer6{}});
  if (variant == "attention") return f(hympo::ActionAttention<Swimmer6>{Swimmer6{}});
  if (variant == "repeat") return f(hympo::ActOrRepeat<Swimmer6>{Swimmer6{}});
  throw hympo::ConfigError("hympo_validate: variant \"" + variant + "\" does not apply to " + name);
}
}  // namespace

RunResult run_swimmer(const RunArgs& a) {
  return with_swimmer(a.task, a.variant, [&a](auto env) { return run(std::move(env), a); });
}
Figures evaluate_swimmer(const EvaluateArgs& e) {
  return with_swimmer(e.task, e.variant, [&e](auto env) { return evaluate_env(std::move(env), e); });
}

}  // namespace control
