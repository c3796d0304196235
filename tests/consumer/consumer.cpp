// SPDX-License-Identifier: Apache-2.0
// A consumer of hympo: samples from a freshly initialised hybrid policy.
#include <hympo/hympo.hpp>

#include <cstdio>

int main() {
  using Space = hympo::HybridSpace<hympo::Continuous<2>, hympo::Categorical<3>>;
  hympo::Rng rng(7);
  hympo::PolicyNetwork<Space> policy(4, {.hidden = {16, 16}});
  policy.init(rng);
  hympo::MatrixX obs = hympo::MatrixX::Zero(4, 1);
  hympo::HybridDistribution<Space> pi;
  policy.forward(obs, pi);
  hympo::ActionBatch<Space> a;
  pi.sample(rng, 5, a);
  std::printf("sampled %ld actions, first gear %d\n", static_cast<long>(a.cols()), a.discrete(0, 0));
  return a.cols() == 5 ? 0 : 1;
}
