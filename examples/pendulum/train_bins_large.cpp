// SPDX-License-Identifier: Apache-2.0
#include "train.hpp"

namespace pendulum {
int train_bins_large(int bins, bool repeat, const Args& a, const Opts& o, const Extra& e) {
  switch (bins) {
    case 21:
      return train(hympo::Discretize<PendulumContinuous, 21>{PendulumContinuous{}}, repeat, a, o, e);
    case 61:
      return train(hympo::Discretize<PendulumContinuous, 61>{PendulumContinuous{}}, repeat, a, o, e);
    default:
      throw hympo::ConfigError("--discretize " + std::to_string(bins) + ": not 21 or 61");
  }
}
}  // namespace pendulum
