// SPDX-License-Identifier: Apache-2.0
#include "train.hpp"

namespace pendulum {
int train_gears(bool repeat, const Args& a, const Opts& o, const Extra& e) {
  return train(PendulumGears{}, repeat, a, o, e);
}
int train_continuous(bool repeat, const Args& a, const Opts& o, const Extra& e) {
  return train(PendulumContinuous{}, repeat, a, o, e);
}
}  // namespace pendulum
