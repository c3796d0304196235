// SPDX-License-Identifier: Apache-2.0
// hympo_pendulum's runs, one function per group of action spaces, each group in its own
// translation unit (train_*.cpp): the 14 agent stacks compile on two cores. More files would
// cost more than they save: each pays about 15 s for what all stacks share (the networks,
// Eigen's kernels), while an extra stack in a file costs 1-2 s.
//
// After training, the evaluation protocol: `protocol_episodes` episodes of the policy mode from
// Rng(7919 seed + 101), printed as protocol_return; `--evaluate FILE` runs the same protocol
// from an exported policy file with PolicyRunner, without training.
#pragma once

#include <chrono>
#include <cstdint>
#include <iostream>
#include <string>
#include <utility>

#include <tasks/classic/pendulum.hpp>
#include <tasks/classic/pendulum_recording.hpp>
#include <type_traits>
#include "../common/protocol.hpp"
#include "../common/run.hpp"

namespace pendulum {

/// What one invocation does besides the shared flags.
struct Job {
  bool act_or_repeat = false;
  std::string evaluate;  ///< --evaluate FILE: the protocol from this policy file, no training
  int protocol_episodes = 100;
  std::string variant;  ///< gears, continuous or binsK, with "-repeat" for act-or-repeat
};

/// The protocol's stream for a seed (the recording's too).
inline std::uint64_t protocol_seed(std::uint64_t seed) { return 7919 * seed + 101; }

using hympo_examples::NoRecorder;

/// --evaluate: the protocol from job.evaluate on `env`, printed as the last stdout line.
template <class Env>
int evaluate(Env env, const Job& job, const hympo_examples::RunArgs& args) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto m = hympo_examples::evaluate_with_protocol(std::move(env), job.evaluate, protocol_seed(args.seed),
                                                        job.protocol_episodes, NoRecorder{});
  hympo_examples::JsonFields j;
  j.add("example", "pendulum").add("evaluate", job.evaluate).add("variant", job.variant);
  j.add("seed", static_cast<std::int64_t>(args.seed)).add("protocol_return", m.at("protocol_return"));
  j.add("eval_return", m.at("eval_return")).add("episodes", job.protocol_episodes);
  j.add("env_steps", std::int64_t{0}).add("learner_steps", std::int64_t{0});
  j.add("wall_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  std::cout << j.line() << std::endl;
  return std::cout ? 0 : 1;
}

/// The run on `env`, through ActOrRepeat when job.act_or_repeat (or its --evaluate); with
/// args.record_path (--record), 5 episodes of the trained policy's mode are recorded after the
/// protocol.
template <class Env>
int train(Env env, const Job& job, const hympo_examples::RunArgs& args, const hympo_examples::Options& o,
          const hympo_examples::JsonFields& extra) {
  if (!job.evaluate.empty()) {
    if (job.act_or_repeat) return evaluate(hympo::ActOrRepeat<Env>(env), job, args);
    return evaluate(env, job, args);
  }
  auto protocol = [&](auto& agent, const auto& e, hympo_examples::RunResult& r) {
    auto penv = e;
    NoRecorder none;
    r.metrics["protocol_return"] =
        hympo_examples::protocol_return(agent, penv, protocol_seed(args.seed), job.protocol_episodes, none);
  };
  if (!args.record_path.empty()) {
    if constexpr (std::is_same_v<Env, PendulumGears> || std::is_same_v<Env, PendulumContinuous>) {
      if (!job.act_or_repeat) {
        Env eval_env = env;
        auto after = [&](auto& agent, const Env& e, hympo_examples::RunResult& r) {
          protocol(agent, e, r);
          record_pendulum(agent, e, args.record_path, 5, protocol_seed(args.seed));
        };
        return hympo_examples::run("pendulum", env, eval_env, args, o, extra, after);
      }
    }
    throw hympo::ConfigError(
        "hympo_pendulum: --record records --mode gears or --mode continuous (not --discretize or --act-or-repeat)");
  }
  if (job.act_or_repeat) {
    hympo::ActOrRepeat<Env> a(env), b(env);
    return hympo_examples::run("pendulum", a, b, args, o, extra, protocol);
  }
  Env eval_env = env;
  return hympo_examples::run("pendulum", env, eval_env, args, o, extra, protocol);
}

using Args = hympo_examples::RunArgs;
using Opts = hympo_examples::Options;
using Extra = hympo_examples::JsonFields;
int train_gears(const Job&, const Args&, const Opts&, const Extra&);                 // train_gears.cpp
int train_continuous(const Job&, const Args&, const Opts&, const Extra&);            // train_gears.cpp
int train_bins(int bins, const Job&, const Args&, const Opts&, const Extra&);        // train_gears.cpp: 3, 5
int train_bins_large(int bins, const Job&, const Args&, const Opts&, const Extra&);  // train_bins.cpp: 11, 21, 61

}  // namespace pendulum
