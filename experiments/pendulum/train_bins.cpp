// SPDX-License-Identifier: Apache-2.0
#include "train.hpp"

namespace pendulum {
int train_bins_large(int bins, const Job& repeat, const Args& a, const Opts& o, const Extra& e) {
  const PendulumContinuous p;
  switch (bins) {
    case 11:
      return train(hympo::Discretize<PendulumContinuous, 11>{p}, repeat, a, o, e);
    case 21:
      return train(hympo::Discretize<PendulumContinuous, 21>{p}, repeat, a, o, e);
    case 61:
      return train(hympo::Discretize<PendulumContinuous, 61>{p}, repeat, a, o, e);
    default:
      throw hympo::ConfigError("--discretize " + std::to_string(bins) + ": not 11, 21 or 61");
  }
}
}  // namespace pendulum
