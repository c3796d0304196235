// SPDX-License-Identifier: Apache-2.0
// hympo_validate: the paper's validation experiments (section 5.1 and appendix) at CPU scale.
// For a task and a list of seeds it trains each requested variant, then writes per run the
// agent's CSV curve, per task a CSV of all evaluation curves, one PNG per experiment group
// (gnuplot: mean over seeds with a min/max band), a markdown table (results.md) and, as the
// last stdout line, one JSON object.
//
//   hympo_validate --task cartpole-swingup --experiments comparison,bins,argmax,repeat --seeds 1,2,3
//   hympo_validate --quick       (cartpole swing-up, continuous vs discrete, 1 seed, 20k steps)
//
// Variants: continuous (MPO), discrete / hybrid (Discretize<..., 3>), bins3..bins61,
// argmax3..argmax61 (ArgmaxRelax<Discretize<..., K>>), repeat (ActOrRepeat); for the reacher
// also hybrid (wrist discretized) and attention (ActionAttention); swimmer6 has continuous,
// hybrid (last two motors discretized), attention and repeat; the acrobot has continuous,
// discrete and repeat; for the lunar lander: hybrid (native), argmax, repeat. Groups:
// comparison, bins, argmax.
//
// After training each run plays the protocol: --protocol-episodes (100) episodes of the policy
// mode from the seed's own stream, printed as protocol_return. --evaluate FILE runs it from a
// policy file (the task, variant and seed from a name <task>_<variant>_seed<k>.policy, or
// --task/--experiments/--seed); --record FILE writes its first episodes for the viewer (one
// for the lunar lander, whose terrain changes every episode).
//
//   hympo_validate --evaluate out/validate/cartpole-swingup/runs/continuous_seed1.policy --record cp.json
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include <tasks/box2d/box2d_world.hpp>
#include "common/sweep.hpp"
#include "validate.hpp"

using control::RunArgs;
using control::RunResult;

namespace {

std::vector<std::string> expand(const std::string& task, const std::vector<std::string>& names) {
  const bool lander = task == "lunar-lander", reacher = task == "reacher-easy", swimmer = task == "swimmer6";
  std::vector<std::string> v;
  auto add = [&](const std::string& x) {
    if (std::find(v.begin(), v.end(), x) == v.end()) v.push_back(x);
  };
  for (const auto& n : names) {
    if (n == "comparison") {
      if (lander)
        add("hybrid");
      else if (reacher)
        for (const char* x : {"continuous", "hybrid", "discrete"}) add(x);
      else if (swimmer)
        for (const char* x : {"continuous", "hybrid"}) add(x);
      else
        for (const char* x : {"continuous", "discrete"}) add(x);
    } else if (n == "bins") {
      for (const char* x : {"bins3", "bins11", "bins21", "bins61"}) add(x);
    } else if (n == "argmax") {
      if (lander)
        add("argmax");
      else
        for (const char* x : {"argmax3", "argmax61"}) add(x);
    } else {
      add(n);
    }
  }
  return v;
}

RunResult dispatch(const RunArgs& a) {
  if (a.task == "lunar-lander") return control::run_lander(a);
  if (a.task == "reacher-easy") return control::run_reacher(a);
  if (a.task == "acrobot-swingup") return control::run_acrobot(a);
  if (a.task == "swimmer6") return control::run_swimmer(a);
  if (a.variant.rfind("bins", 0) == 0 && a.task.rfind("cartpole", 0) == 0) return control::run_cartpole_bins(a);
  if (a.variant.rfind("argmax", 0) == 0 && a.task.rfind("cartpole", 0) == 0) return control::run_cartpole_argmax(a);
  return control::run_cartpole(a);
}

control::Figures evaluate(const std::string& file, const std::string& task, const std::string& variant,
                          std::uint64_t seed, int episodes, const std::string& record) {
  const control::EvaluateArgs e{file, task, variant, seed, episodes, record};
  if (task == "lunar-lander") return control::evaluate_lander(e);
  if (task == "reacher-easy") return control::evaluate_reacher(e);
  if (task == "acrobot-swingup") return control::evaluate_acrobot(e);
  if (task == "swimmer6") return control::evaluate_swimmer(e);
  if (variant.rfind("bins", 0) == 0) return control::evaluate_cartpole_bins(e);
  if (variant.rfind("argmax", 0) == 0) return control::evaluate_cartpole_argmax(e);
  return control::evaluate_cartpole(e);
}

std::vector<std::string> variants_of(const std::string& task) {
  if (task == "lunar-lander") return {"hybrid", "argmax", "repeat"};
  if (task == "reacher-easy") return {"continuous", "hybrid", "discrete", "attention", "repeat"};
  if (task == "acrobot-swingup") return {"continuous", "discrete", "hybrid", "repeat"};
  if (task == "swimmer6") return {"continuous", "hybrid", "attention", "repeat"};
  return {"continuous", "discrete", "hybrid",  "repeat",   "bins3",    "bins11",
          "bins21",     "bins61",   "argmax3", "argmax11", "argmax21", "argmax61"};
}

std::string group_of(const std::string& variant) {
  if (variant.rfind("bins", 0) == 0) return "bins";
  if (variant.rfind("argmax", 0) == 0) return "argmax";
  if (variant == "repeat" || variant == "attention") return "meta";
  return "comparison";
}

}  // namespace

int main(int argc, char** argv) {
  hympo_examples::SweepSpec spec;
  spec.program = "hympo_validate";
  spec.description = "the paper's validation experiments on Box2D tasks";
  spec.tasks = {"cartpole-swingup", "cartpole-balance", "acrobot-swingup", "reacher-easy", "swimmer6", "lunar-lander"};
  spec.groups_help = "comparison, bins, argmax";
  spec.default_out = "out/validate";
  spec.quick_help = "cartpole swing-up, continuous vs discrete, seed 1, 20k steps (a few minutes)";
  spec.base.warmup_steps = 2000;
  spec.expand = expand;
  spec.variants_of = variants_of;
  spec.dispatch = dispatch;
  spec.evaluate = evaluate;
  spec.can_record = true;
  spec.has_protocol = true;
  spec.task_in_policy_name = true;
  spec.group_of = group_of;
  spec.before_threads = [] { control::box2d_warm_up(); };  // Box2D's lazy global init
  return hympo_examples::run_sweep(argc, argv, spec);
}
