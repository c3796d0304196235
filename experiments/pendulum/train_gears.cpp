// SPDX-License-Identifier: Apache-2.0
#include "train.hpp"

namespace pendulum {
int train_gears(const Job& repeat, const Args& a, const Opts& o, const Extra& e) {
  return train(PendulumGears{}, repeat, a, o, e);
}
int train_continuous(const Job& repeat, const Args& a, const Opts& o, const Extra& e) {
  return train(PendulumContinuous{}, repeat, a, o, e);
}
int train_bins(int bins, const Job& repeat, const Args& a, const Opts& o, const Extra& e) {
  const PendulumContinuous p;
  if (bins == 3) return train(hympo::Discretize<PendulumContinuous, 3>{p}, repeat, a, o, e);
  if (bins == 5) return train(hympo::Discretize<PendulumContinuous, 5>{p}, repeat, a, o, e);
  return train_bins_large(bins, repeat, a, o, e);
}
}  // namespace pendulum
