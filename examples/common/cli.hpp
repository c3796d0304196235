// SPDX-License-Identifier: Apache-2.0
// The flags every example program shares, defined once: --seed --steps --out --config --quick
// --eval-episodes --eval-every --periodic-eval-episodes --threaded --checkpoint-every --resume
// (the experiment programs add --seeds, --task, --experiments and --jobs), and main()'s error
// handling. Every value is checked when parsed, before any work.
#pragma once

#include <CLI/CLI.hpp>
#include <hympo/core/error.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <limits>
#include <string>

namespace hympo_examples {

struct Options {
  std::uint64_t seed = 1;
  std::int64_t steps = 30000;
  std::string out;
  std::string config;
  bool quick = false;
  int eval_episodes = 50;          ///< final evaluation
  std::int64_t eval_every = 1000;  ///< periodic evaluation (0: none)
  int periodic_eval_episodes = 10;
  bool threaded = false;
  double threshold = std::nan("");    ///< report the env steps of the first periodic eval >= this
  std::int64_t checkpoint_every = 0;  ///< write the checkpoint at episode ends every N env steps
  std::string resume;                 ///< continue from this checkpoint up to --steps in total
};

/// The flags shared by every program. `single_run`: the program trains one run (the
/// experiment programs have --seeds and name the files of their runs themselves).
inline void add_common_options(CLI::App& app, Options& o, bool single_run = true) {
  const auto steps_range = CLI::Range(std::int64_t{0}, std::int64_t{1} << 50);
  // Given twice, the last value wins (scripts/demo passes its defaults before the user's).
  if (single_run)
    app.add_option("--seed", o.seed, "random seed (same seed + binary = same run)")->capture_default_str()->take_last();
  app.add_option("--steps", o.steps, "environment steps to train (in total, a resumed run included)")
      ->capture_default_str()
      ->check(steps_range)
      ->take_last();
  app.add_option("--config", o.config, "JSON file overriding AgentConfig and run-option fields (strict: unknown keys are errors)")
      ->check(CLI::ExistingFile);
  app.add_flag("--quick", o.quick, "a short run (a few minutes at most)");
  app.add_option("--eval-episodes", o.eval_episodes, "episodes of the final evaluation (policy mode)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1'000'000))
      ->take_last();
  app.add_option("--eval-every", o.eval_every, "env steps between periodic evaluations (0: none)")
      ->capture_default_str()
      ->check(steps_range);
  app.add_option("--periodic-eval-episodes", o.periodic_eval_episodes, "episodes per periodic evaluation")
      ->capture_default_str()
      ->check(CLI::Range(1, 1'000'000));
  app.add_flag("--threaded", o.threaded, "actor thread + learner thread (not bit-reproducible)");
  if (single_run) {
    app.add_option("--out", o.out, "directory for curve.csv, config.json, result.json (and checkpoint.hympo)")->take_last();
    app.add_option("--checkpoint-every", o.checkpoint_every,
                   "write <out>/checkpoint.hympo at the first episode end after every N env steps (atomic)")
        ->check(steps_range);
    app.add_option("--resume", o.resume, "continue training from this checkpoint up to --steps env steps in total")
        ->check(CLI::ExistingFile);
  }
}

/// Checks that need several flags; call after parsing, before any work.
inline void check_common_options(const Options& o) {
  if (o.checkpoint_every > 0 && o.out.empty())
    throw hympo::ConfigError("--checkpoint-every needs --out (the checkpoint is <out>/checkpoint.hympo)");
}

/// main() body: parse, run, and turn errors into one readable line and exit code 2.
template <class F>
int guarded_main(F&& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}

}  // namespace hympo_examples
