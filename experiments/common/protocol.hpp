// SPDX-License-Identifier: Apache-2.0
// An evaluation protocol shared by the experiment programs whose figure is a mean return
// (hympo_validate, hympo_furuta): after training, `episodes` episodes of the policy mode from
// the seed's own stream, printed as protocol_return; --evaluate FILE runs the same from a
// policy file with PolicyRunner, and a recorder (begin(env) after each reset, step(env, action,
// reward) after each step, save() at the end) may watch the episodes for --record.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>

#include "cli.hpp"
#include "experiment.hpp"

namespace hympo_examples {

/// The protocol's recorder when nothing is recorded.
struct NoRecorder {
  template <class Env>
  void begin(const Env&) {}
  template <class Env, class A>
  void step(const Env&, const A&, double) {}
  void save() {}
};

/// Mean return of `episodes` episodes of `actor`'s policy mode (an Agent or a PolicyRunner).
template <class Actor, class Env, class Recorder>
double protocol_return(Actor& actor, Env& env, std::uint64_t seed, int episodes, Recorder& rec) {
  hympo::Rng rng(seed);
  double total = 0;
  for (int k = 0; k < episodes; ++k) {
    hympo::TimeStep ts = env.reset(rng);
    rec.begin(env);
    while (!ts.last()) {
      const auto& a = actor.act(ts.observation);
      ts = env.step(a);
      total += ts.reward;
      rec.step(env, a, ts.reward);
    }
  }
  rec.save();
  return episodes > 0 ? total / episodes : 0.0;
}

/// run_experiment, then the protocol from Rng(seed) (metrics["protocol_return"]);
/// `recorder(path)` makes the recorder for args.record_path.
template <class Env, class MakeRecorder>
RunResult run_with_protocol(Env env, const RunArgs& args, std::uint64_t seed, MakeRecorder recorder) {
  auto protocol = [&](auto& agent, auto& eval_env, RunResult& r) {
    auto rec = recorder(args.record_path);
    r.metrics["protocol_return"] = protocol_return(agent, eval_env, seed, args.protocol_episodes, rec);
  };
  return run_experiment(std::move(env), args, protocol);
}

/// --evaluate: the protocol from the policy file on `env` (protocol_return, eval_return, episodes).
template <class Env, class Recorder>
std::map<std::string, double> evaluate_with_protocol(Env env, const std::string& file, std::uint64_t seed, int episodes,
                                                     Recorder rec) {
  auto runner = hympo::PolicyRunner<typename Env::action_space>::load(file);
  warn_if_other_task(runner.spec(), env.spec(), file);
  const double r = protocol_return(runner, env, seed, episodes, rec);
  return {{"protocol_return", r}, {"eval_return", r}, {"episodes", episodes}};
}

}  // namespace hympo_examples
