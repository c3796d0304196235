// SPDX-License-Identifier: Apache-2.0
#include "cli.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>

#include <hympo/json/config.hpp>
#include "cli_checks.hpp"
#include "cli_detail.hpp"
#include "run_result.hpp"

namespace hympo_examples {

void add_shared_flags(CLI::App& app, Options& o, bool single_run) {
  const auto steps_range = CLI::Range(std::int64_t{0}, std::int64_t{1} << 50);
  // Given twice, the last value wins (scripts/demo passes its defaults before the user's).
  if (single_run)
    app.add_option("--seed", o.seed, "random seed (same seed + binary = same run)")
        ->capture_default_str()
        ->check(seed_check())
        ->take_last();
  app.add_option("--steps", o.steps, "environment steps to train (in total, a resumed run included)")
      ->capture_default_str()
      ->check(steps_range)
      ->take_last();
  app.add_option("--config", o.config,
                 "JSON file overriding AgentConfig and run-option fields (strict: unknown keys are errors)")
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
  app.add_option("--learner-threads", o.learner_threads,
                 "threads of each learner step (0: automatic; the results are the same at any count)")
      ->check(CLI::Range(0, 256));
  if (!single_run) return;  // the sweeps name their runs' files themselves (sweep.cpp)
  app.add_option("--out", o.out, "directory for curve.csv, config.json, result.json (and checkpoint.hympo)")
      ->take_last();
  app.add_option("--checkpoint-every", o.checkpoint_every,
                 "write <out>/checkpoint.hympo at the first episode end after every N env steps (atomic)")
      ->check(steps_range);
  app.add_option("--resume", o.resume, "continue training from this checkpoint up to --steps env steps in total")
      ->check(CLI::ExistingFile);
}

Flags::Flags(const std::string& description, Options& o) : app_(std::make_unique<CLI::App>(description)), o_(o) {
  add_shared_flags(*app_, o, true);
}

Flags::~Flags() = default;

Flags& Flags::option(const std::string& name, std::string& v, const std::string& help,
                     const std::vector<std::string>& choices) {
  auto* opt = app_->add_option(name, v, help)->capture_default_str();
  if (!choices.empty()) opt->check(CLI::IsMember(choices));
  return *this;
}
Flags& Flags::option(const std::string& name, int& v, const std::string& help, const std::vector<int>& choices) {
  auto* opt = app_->add_option(name, v, help);
  if (!choices.empty()) opt->check(CLI::IsMember(choices));
  return *this;
}
Flags& Flags::flag(const std::string& name, bool& v, const std::string& help) {
  app_->add_flag(name, v, help);
  return *this;
}
int Flags::parse(int argc, char** argv) {
  try {
    app_->parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app_->exit(e);
  }
  if (o_.checkpoint_every > 0 && o_.out.empty())
    throw hympo::ConfigError("--checkpoint-every needs --out (the checkpoint is <out>/checkpoint.hympo)");
  if (!o_.out.empty()) std::filesystem::create_directories(o_.out);
  return -1;
}
bool Flags::given(const std::string& name) const { return app_->count(name) > 0; }
CLI::App& Flags::app() { return *app_; }

RunArgs make_args(const Options& o, const hympo::AgentConfig& base) {
  RunArgs a;
  a.seed = o.seed;
  a.steps = o.steps;
  a.final_eval_episodes = o.eval_episodes;
  a.config = base;
  if (!o.config.empty()) hympo::load_config(o.config, a.config, a.options);
  if (o.threaded) a.options.threaded = true;
  if (o.learner_threads >= 0) a.options.learner_threads = o.learner_threads;
  a.options.eval_every = o.eval_every;
  a.options.eval_episodes = o.periodic_eval_episodes;
  if (!o.out.empty()) a.options.csv_path = (std::filesystem::path(o.out) / "curve.csv").string();
  if (o.checkpoint_every > 0) {
    a.options.checkpoint_every = o.checkpoint_every;
    a.options.checkpoint_path = (std::filesystem::path(o.out) / "checkpoint.hympo").string();
  }
  a.resume_path = o.resume;
  a.threshold = o.threshold;
  a.config.validate();
  a.options.validate();
  return a;
}

}  // namespace hympo_examples
