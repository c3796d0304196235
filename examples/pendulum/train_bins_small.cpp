// SPDX-License-Identifier: Apache-2.0
#include "train.hpp"

namespace pendulum {
int train_bins_small(int bins, bool repeat, const Args& a, const Opts& o, const Extra& e) {
  switch (bins) {
    case 3:
      return train(hympo::Discretize<PendulumContinuous, 3>{PendulumContinuous{}}, repeat, a, o, e);
    case 5:
      return train(hympo::Discretize<PendulumContinuous, 5>{PendulumContinuous{}}, repeat, a, o, e);
    case 11:
      return train(hympo::Discretize<PendulumContinuous, 11>{PendulumContinuous{}}, repeat, a, o, e);
    default:
      throw hympo::ConfigError("--discretize " + std::to_string(bins) + ": not 3, 5 or 11");
  }
}
}  // namespace pendulum
