// SPDX-License-Identifier: Apache-2.0
// hympo_pamdp's Moving and Sliding agents (the hybrid, argmax and bins5 stacks), in their own
// translation unit.
#include <tasks/pamdp/moving.hpp>
#include "pamdp.hpp"

namespace hympo_pamdp {

hympo_examples::RunResult dispatch_moving(const hympo_examples::RunArgs& a) {
  return a.task == "sliding" ? dispatch_task<moving::Sliding>(a) : dispatch_task<moving::Moving>(a);
}
std::map<std::string, double> evaluate_moving(const std::string& file, const std::string& task,
                                              const std::string& variant, std::uint64_t seed, int episodes,
                                              const std::string& record) {
  if (task == "sliding") return evaluate_task<moving::Sliding>(file, variant, seed, episodes, record);
  return evaluate_task<moving::Moving>(file, variant, seed, episodes, record);
}

}  // namespace hympo_pamdp
