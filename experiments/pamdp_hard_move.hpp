// SPDX-License-Identifier: Apache-2.0
// hympo_pamdp's Hard Move(N) agents (the hybrid, argmax and bins5 stacks): defined here and
// instantiated for one N in each pamdp_hard_move_<N>.cpp, so the four compile in parallel.
#pragma once

#include <tasks/pamdp/hard_move.hpp>
#include "pamdp.hpp"

namespace hympo_pamdp {

template <int N>
hympo_examples::RunResult dispatch_hard_move(const hympo_examples::RunArgs& a) {
  return dispatch_task<hard_move::HardMove<N>>(a);
}
template <int N>
std::map<std::string, double> evaluate_hard_move(const std::string& file, const std::string& variant,
                                                 std::uint64_t seed, int episodes, const std::string& record) {
  return evaluate_task<hard_move::HardMove<N>>(file, variant, seed, episodes, record);
}

}  // namespace hympo_pamdp

/// The explicit instantiation of Hard Move(N)'s agents in one translation unit.
#define HYMPO_PAMDP_HARD_MOVE(N)                                                                                    \
  template hympo_examples::RunResult hympo_pamdp::dispatch_hard_move<N>(const hympo_examples::RunArgs&);            \
  template std::map<std::string, double> hympo_pamdp::evaluate_hard_move<N>(const std::string&, const std::string&, \
                                                                            std::uint64_t, int, const std::string&);
