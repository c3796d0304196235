// SPDX-License-Identifier: Apache-2.0
// hympo_pamdp's Hard Goal agents (the hybrid, argmax and bins5 stacks), in their own
// translation unit.
#include <tasks/pamdp/hard_goal.hpp>
#include "pamdp.hpp"

namespace hympo_pamdp {

hympo_examples::RunResult dispatch_hard_goal(const hympo_examples::RunArgs& a) {
  return dispatch_task<goal::HardGoal>(a);
}
std::map<std::string, double> evaluate_hard_goal(const std::string& file, const std::string& variant,
                                                 std::uint64_t seed, int episodes, const std::string& record) {
  return evaluate_task<goal::HardGoal>(file, variant, seed, episodes, record);
}

}  // namespace hympo_pamdp
