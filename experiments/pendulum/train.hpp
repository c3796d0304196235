// SPDX-License-Identifier: Apache-2.0
// hympo_pendulum's runs, one function per group of action spaces, each group in its own
// translation unit (train_*.cpp): the 14 agent stacks compile on two cores. More files would
// cost more than they save: each pays about 15 s for what all stacks share (the networks,
// Eigen's kernels), while an extra stack in a file costs 1-2 s.
#pragma once

#include <string>

#include <tasks/classic/pendulum.hpp>
#include <tasks/classic/pendulum_recording.hpp>
#include <type_traits>
#include "../common/run.hpp"

namespace pendulum {

/// The run on `env`, through ActOrRepeat when `act_or_repeat`; with args.record_path (--record),
/// 5 episodes of the trained policy's mode are recorded after the final evaluation.
template <class Env>
int train(Env env, bool act_or_repeat, const hympo_examples::RunArgs& args, const hympo_examples::Options& o,
          const hympo_examples::JsonFields& extra) {
  if (!args.record_path.empty()) {
    if constexpr (std::is_same_v<Env, PendulumGears> || std::is_same_v<Env, PendulumContinuous>) {
      if (!act_or_repeat) {
        Env eval_env = env;
        auto after = [&](auto& agent, const Env& e, hympo_examples::RunResult&) {
          record_pendulum(agent, e, args.record_path, 5, 7919 * args.seed + 101);
        };
        return hympo_examples::run("pendulum", env, eval_env, args, o, extra, after);
      }
    }
    throw hympo::ConfigError(
        "hympo_pendulum: --record records --mode gears or --mode continuous (not --discretize or --act-or-repeat)");
  }
  if (act_or_repeat) {
    hympo::ActOrRepeat<Env> a(env), b(env);
    return hympo_examples::run("pendulum", a, b, args, o, extra);
  }
  Env eval_env = env;
  return hympo_examples::run("pendulum", env, eval_env, args, o, extra);
}

using Args = hympo_examples::RunArgs;
using Opts = hympo_examples::Options;
using Extra = hympo_examples::JsonFields;
int train_gears(bool act_or_repeat, const Args&, const Opts&, const Extra&);           // train_gears.cpp
int train_continuous(bool act_or_repeat, const Args&, const Opts&, const Extra&);      // train_gears.cpp
int train_bins(int bins, bool act_or_repeat, const Args&, const Opts&, const Extra&);  // train_gears.cpp: 3, 5
int train_bins_large(int bins, bool act_or_repeat, const Args&, const Opts&,
                     const Extra&);  // train_bins.cpp: 11, 21, 61

}  // namespace pendulum
