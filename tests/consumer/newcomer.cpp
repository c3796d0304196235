// SPDX-License-Identifier: Apache-2.0
// The newcomer's program from the foundation issue's acceptance: copy include/, compile with
// -std=c++20 -I include -I /usr/include/eigen3 and nothing else.
#include <hympo/hympo.hpp>

#include <iostream>

using Gripper = hympo::HybridSpace<hympo::Continuous<4>, hympo::Categorical<2>>;
static_assert(Gripper::continuous_dims == 4 && Gripper::discrete_dims == 1);
static_assert(Gripper::choices[0] == 2 && Gripper::logits_dims == 2 && Gripper::onehot_dims == 2);

int main() {
  hympo::Action<Gripper> a;
  a.continuous << 0.1f, -0.2f, 0.0f, 0.05f;
  a.discrete[0] = 1;
  std::cout << "velocity " << a.continuous.transpose() << " gripper " << a.discrete[0] << "\n";
  return a.continuous.size() == 4 && a.discrete.size() == 1 ? 0 : 1;
}
