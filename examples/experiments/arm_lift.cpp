// SPDX-License-Identifier: Apache-2.0
// hympo_arm_lift: the paper's reach-grasp-lift experiments (sections 5.2 and 5.3.2): MPO with a
// continuous gripper against Hybrid MPO with a discrete gripper {-1, 1} (close / open at full
// speed), with act-or-repeat, and with both, on the ODE model of arm_lift.hpp.
//
//   hympo_arm_lift --seeds 1,2,3 --steps 300000 --jobs 2
//   hympo_arm_lift --quick     (continuous vs discrete gripper, seed 1, 20k steps)
//
// Variants: continuous, discrete (Discretize<ArmLift, 2, 4>), repeat (ActOrRepeat<ArmLift>),
// both (ActOrRepeat<Discretize<ArmLift, 2, 4>>). Groups: comparison (continuous, discrete),
// meta (repeat, both), all.
#include <string>
#include <vector>

#include "../common/sweep.hpp"
#include "../ode/arm_lift.hpp"

namespace {

using arm_lift::ArmLift;
using DiscreteGripper = hympo::Discretize<ArmLift, 2, 4>;  // dim 4, the gripper, becomes {-1, 1}

std::vector<std::string> expand(const std::string&, const std::vector<std::string>& names) {
  std::vector<std::string> v;
  for (const auto& n : names) {
    if (n == "comparison" || n == "all") v.insert(v.end(), {"continuous", "discrete"});
    if (n == "meta" || n == "all") v.insert(v.end(), {"repeat", "both"});
    if (n != "comparison" && n != "meta" && n != "all") v.push_back(n);
  }
  return v;
}

hympo_examples::RunResult dispatch(const hympo_examples::RunArgs& a) {
  using hympo_examples::run_experiment;
  if (a.variant == "continuous") return run_experiment(ArmLift{}, a);
  if (a.variant == "discrete") return run_experiment(DiscreteGripper{ArmLift{}}, a);
  if (a.variant == "repeat") return run_experiment(hympo::ActOrRepeat<ArmLift>{ArmLift{}}, a);
  if (a.variant == "both") return run_experiment(hympo::ActOrRepeat<DiscreteGripper>{DiscreteGripper{ArmLift{}}}, a);
  throw hympo::ConfigError("hympo_arm_lift: variant \"" + a.variant + "\" is not continuous, discrete, repeat or both");
}

}  // namespace

int main(int argc, char** argv) {
  hympo_examples::SweepSpec spec;
  spec.program = "hympo_arm_lift";
  spec.description = "reach, grasp and lift: continuous vs discrete gripper, act-or-repeat (ODE)";
  spec.tasks = {"arm-lift"};
  spec.default_experiments = "all";
  spec.groups_help = "comparison, meta, all";
  spec.default_out = "out/arm_lift";
  spec.default_steps = 300000;
  spec.default_eval_every = 20000;
  spec.quick_help = "continuous vs discrete gripper, seed 1, 20k steps (a few minutes)";
  spec.quick_experiments = "comparison";
  spec.base.warmup_steps = 2000;
  spec.expand = expand;
  spec.variants_of = [](const std::string&) {
    return std::vector<std::string>{"continuous", "discrete", "repeat", "both"};
  };
  spec.dispatch = dispatch;
  spec.group_of = [](const std::string& v) {
    return v == "repeat" || v == "both" ? std::string("meta") : std::string("comparison");
  };
  spec.before_threads = [] { ode_support::init(); };
  return hympo_examples::run_sweep(argc, argv, spec);
}
