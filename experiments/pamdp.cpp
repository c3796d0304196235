// SPDX-License-Identifier: Apache-2.0
// hympo_pamdp: Hybrid MPO on the parameterised-action benchmarks (tasks/pamdp: Platform and
// Robot Soccer Goal; "goal" is the benchmark's rule, "goal-kick-xy" our variant whose kick-to
// aims at (x, y), never compared with published figures; Hard Goal, its shots split in five
// each (Continuous<12>, Categorical<11>); Moving and Sliding (gym-hybrid: accelerate, turn or
// break, and stop inside a target); Hard Move(n), "hard-move-<n>" for
// n = 4, 6, 8, 10: n on/off actuators and one magnitude), against the relaxations the
// parameterised-action literature compares:
//   hybrid   HybridSpace<Continuous<P>, Categorical<3>>: the category picks the action, its
//            own parameters are used (the PAMDP structure, natively; P = 3 on Platform, 4 on
//            Goal); Hard Move: HybridSpace<Continuous<1>, Categorical<2> x n>
//   argmax   ArgmaxRelax: 3 continuous weights whose largest picks the action (the fully
//            continuous relaxation P-DQN-style methods avoid), plain continuous MPO
//   bins5    Discretize<..., 5>: each parameter as 5 choices, a fully discrete agent
//
//   hympo_pamdp --task platform --seeds 1,2,3 --steps 300000 --jobs 2
//   hympo_pamdp --task goal --seeds 1,2,3 --steps 300000 --jobs 2
//   hympo_pamdp --quick       (platform, the three agents, seed 1, 20k steps)
//   hympo_pamdp --task goal --experiments hybrid --seed 1
//               --evaluate out/pamdp/goal/runs/hybrid_seed1.policy --episodes 100
//   hympo_pamdp --evaluate docs/results/policies/platform_hybrid_seed1.policy
//               (task, variant and seed from a committed name, <task>_<variant>_seed<k>)
//
// After training each agent runs the protocol: 100 episodes with the policy mode from the
// seed's protocol stream, reporting the mean return and how often the episode reached its
// goal (Platform: the end of the course, printed as success_rate; Goal: a goal, printed as
// goal_probability);
// --evaluate reproduces it from a policy file.
#include <string>
#include <vector>

#include "common/sweep.hpp"
#include "pamdp.hpp"

namespace {

using namespace hympo_pamdp;

std::vector<std::string> expand(const std::string&, const std::vector<std::string>& names) {
  std::vector<std::string> v;
  for (const auto& n : names) {
    if (n == "comparison")
      v.insert(v.end(), {"hybrid", "argmax", "bins5"});
    else
      v.push_back(n);
  }
  return v;
}

hympo_examples::RunResult dispatch(const hympo_examples::RunArgs& a) {
  if (a.task == "moving" || a.task == "sliding") return dispatch_moving(a);
  if (a.task == "hard-goal") return dispatch_hard_goal(a);
  if (a.task == "hard-move-4") return dispatch_hard_move<4>(a);
  if (a.task == "hard-move-6") return dispatch_hard_move<6>(a);
  if (a.task == "hard-move-8") return dispatch_hard_move<8>(a);
  if (a.task == "hard-move-10") return dispatch_hard_move<10>(a);
  if (a.task != "platform") return dispatch_goal(a);
  return dispatch_task<Platform>(a);
}

std::map<std::string, double> evaluate(const std::string& file, const std::string& task, const std::string& variant,
                                       std::uint64_t seed, int episodes, const std::string& record) {
  if (task == "moving" || task == "sliding") return evaluate_moving(file, task, variant, seed, episodes, record);
  if (task == "hard-goal") return evaluate_hard_goal(file, variant, seed, episodes, record);
  if (task == "hard-move-4") return evaluate_hard_move<4>(file, variant, seed, episodes, record);
  if (task == "hard-move-6") return evaluate_hard_move<6>(file, variant, seed, episodes, record);
  if (task == "hard-move-8") return evaluate_hard_move<8>(file, variant, seed, episodes, record);
  if (task == "hard-move-10") return evaluate_hard_move<10>(file, variant, seed, episodes, record);
  if (task != "platform") return evaluate_goal(file, task, variant, seed, episodes, record);
  return evaluate_task<Platform>(file, variant, seed, episodes, record);
}

}  // namespace

int main(int argc, char** argv) {
  hympo_examples::SweepSpec spec;
  spec.program = "hympo_pamdp";
  spec.description =
      "Hybrid MPO on the parameterised-action benchmarks: native hybrid vs argmax vs bins (Platform, Robot Soccer "
      "Goal, Hard Goal, Moving, Sliding, Hard Move(n))";
  spec.tasks = {"platform", "goal",        "goal-kick-xy", "hard-goal",   "moving",
                "sliding",  "hard-move-4", "hard-move-6",  "hard-move-8", "hard-move-10"};
  spec.task_in_policy_name = true;
  spec.default_out = "out/pamdp";
  spec.default_steps = 300000;
  spec.default_eval_every = 10000;
  spec.quick_help = "platform, the three agents, seed 1, 20k steps (a few minutes)";
  spec.base.warmup_steps = 1000;
  spec.expand = expand;
  spec.variants_of = [](const std::string&) { return std::vector<std::string>{"hybrid", "argmax", "bins5"}; };
  spec.dispatch = dispatch;
  spec.group_of = [](const std::string&) { return std::string("comparison"); };
  spec.evaluate = evaluate;
  spec.has_protocol = true;
  spec.can_record = true;
  return hympo_examples::run_sweep(argc, argv, spec);
}
