// SPDX-License-Identifier: Apache-2.0
// What the single-run example programs share: the flags (cli.hpp), one run (experiment.hpp)
// and its ending (report.hpp: config.json, result.json and the last stdout line, one JSON
// object). Only the run itself is a template; the rest is compiled once.
#pragma once

#include <hympo/hympo.hpp>

#include <cstdio>
#include <filesystem>
#include <string>

#include "cli.hpp"
#include "experiment.hpp"
#include "report.hpp"

namespace hympo_examples {

/// Trains, evaluates, writes --out files and prints the JSON result as the last stdout line;
/// `after(agent, eval_env, result)` runs after the final evaluation (run_experiment's Extra).
template <class Env, class After = NoExtraEval>
int run(const std::string& name, Env& env, Env& eval_env, const RunArgs& args, const Options& o,
        const JsonFields& extra = {}, After after = {}) {
  if (!o.out.empty()) write_config(o.out, args.config, args.options);
  std::fprintf(stderr,
               "[%s] seed %llu, %lld env steps, %s; agent: policy %zu layers, critic %zu layers, batch %td x %td\n",
               name.c_str(), static_cast<unsigned long long>(args.seed), static_cast<long long>(args.steps),
               args.options.threaded ? "actor+learner threads" : "single thread", args.config.policy.hidden.size(),
               args.config.critic.hidden.size(), args.config.batch_size, args.config.replay.sequence_length);
  return report_single_run(name, run_experiment(env, eval_env, args, after), args, o, extra);
}

}  // namespace hympo_examples
