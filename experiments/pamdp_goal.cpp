// SPDX-License-Identifier: Apache-2.0
// hympo_pamdp's Robot Soccer Goal agents (the hybrid, argmax and bins5 stacks), in their own
// translation unit so they compile beside Platform's (pamdp.cpp).
#include "pamdp.hpp"

namespace hympo_pamdp {

hympo_examples::RunResult dispatch_goal(const hympo_examples::RunArgs& a) {
  return a.task == "goal-kick-xy" ? dispatch_task<GoalKickXY>(a) : dispatch_task<Goal>(a);
}
std::map<std::string, double> evaluate_goal(const std::string& file, const std::string& task,
                                            const std::string& variant, std::uint64_t seed, int episodes,
                                            const std::string& record) {
  if (task == "goal-kick-xy") return evaluate_task<GoalKickXY>(file, variant, seed, episodes, record);
  return evaluate_task<Goal>(file, variant, seed, episodes, record);
}

}  // namespace hympo_pamdp
