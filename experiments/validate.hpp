// SPDX-License-Identifier: Apache-2.0
// The Box2D tasks' runs for hympo_validate (one function per task, in validate_*.cpp), and the
// evaluation protocol they share: after training, `episodes` episodes of the policy mode from
// the seed's own protocol stream (protocol_return); --evaluate FILE runs the same from a policy
// file, and --record FILE writes its first episodes for the viewer (tasks/box2d/recording.hpp).
#pragma once

#include <map>
#include <string>

#include <tasks/box2d/recording.hpp>
#include "common/protocol.hpp"

namespace control {

using hympo_examples::RunArgs;
using hympo_examples::RunResult;

/// Runs `variant` of `task` (defined in the validate_*.cpp files); throws hympo::ConfigError
/// for a combination that does not exist (e.g. attention on a one-actuator task).
RunResult run_cartpole(const RunArgs& args);
RunResult run_cartpole_bins(const RunArgs& args);
RunResult run_cartpole_argmax(const RunArgs& args);
RunResult run_lander(const RunArgs& args);
RunResult run_reacher(const RunArgs& args);
RunResult run_acrobot(const RunArgs& args);
RunResult run_swimmer(const RunArgs& args);

/// The protocol from a policy file of `variant` (--evaluate), the same task files' dispatch.
using Figures = std::map<std::string, double>;
struct EvaluateArgs {
  std::string file, task, variant;
  std::uint64_t seed;
  int episodes;
  std::string record;
};
Figures evaluate_cartpole(const EvaluateArgs& e);
Figures evaluate_cartpole_bins(const EvaluateArgs& e);
Figures evaluate_cartpole_argmax(const EvaluateArgs& e);
Figures evaluate_lander(const EvaluateArgs& e);
Figures evaluate_reacher(const EvaluateArgs& e);
Figures evaluate_acrobot(const EvaluateArgs& e);
Figures evaluate_swimmer(const EvaluateArgs& e);

inline std::uint64_t protocol_seed(std::uint64_t seed) { return 104729 * seed + 13; }

/// Trains `env` as run_experiment does, then runs the protocol (protocol_return).
template <class Env>
RunResult run(Env env, const RunArgs& a) {
  return hympo_examples::run_with_protocol(std::move(env), a, protocol_seed(a.seed),
                                           [](const std::string& path) { return Box2dRecorder<Env>(path, 10); });
}

/// The protocol from the policy file `e.file` on `env`.
template <class Env>
Figures evaluate_env(Env env, const EvaluateArgs& e) {
  return hympo_examples::evaluate_with_protocol(std::move(env), e.file, protocol_seed(e.seed), e.episodes,
                                                Box2dRecorder<Env>(e.record, 10));
}

}  // namespace control
