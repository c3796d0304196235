// SPDX-License-Identifier: Apache-2.0
// What every example program shares: the flags (--seed --steps --out --config --quick
// --eval-episodes --eval-every --threaded), the training run with periodic evaluation, the
// CSV learning curve and saved config in --out, and the last stdout line: one JSON object.
#pragma once

#include <CLI/CLI.hpp>
#include <hympo/hympo.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>

#include "config_json.hpp"

namespace hympo_examples {

struct Options {
  std::uint64_t seed = 1;
  std::int64_t steps = 30000;
  std::string out;
  std::string config;
  bool quick = false;
  int eval_episodes = 50;         ///< final evaluation
  std::int64_t eval_every = 1000;  ///< periodic evaluation (0: none)
  int periodic_eval_episodes = 10;
  bool threaded = false;
  double threshold = std::nan("");  ///< report the env steps of the first periodic eval >= this
  std::int64_t checkpoint_every = 0;  ///< write <out>/checkpoint.hympo at episode ends every N env steps
  std::string resume;                 ///< continue from this checkpoint up to --steps in total
};

inline void add_common_options(CLI::App& app, Options& o) {
  // Given twice, the last value wins (scripts/demo passes its defaults before the user's).
  app.add_option("--seed", o.seed, "random seed (same seed + binary = same run)")->capture_default_str()->take_last();
  app.add_option("--steps", o.steps, "environment steps to train")->capture_default_str()->take_last();
  app.add_option("--out", o.out, "directory for curve.csv, config.json and result.json")->take_last();
  app.add_option("--config", o.config, "JSON file overriding AgentConfig fields (strict: unknown keys are errors)");
  app.add_flag("--quick", o.quick, "a short run (a few minutes at most)");
  app.add_option("--eval-episodes", o.eval_episodes, "episodes of the final evaluation (policy mode)")
      ->capture_default_str()
      ->take_last();
  app.add_option("--eval-every", o.eval_every, "env steps between periodic evaluations (0: none)")
      ->capture_default_str();
  app.add_option("--periodic-eval-episodes", o.periodic_eval_episodes, "episodes per periodic evaluation")
      ->capture_default_str();
  app.add_flag("--threaded", o.threaded, "actor thread + learner thread (not bit-reproducible)");
  app.add_option("--checkpoint-every", o.checkpoint_every,
                 "write <out>/checkpoint.hympo at the first episode end after every N env steps (atomic)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--resume", o.resume, "continue training from this checkpoint up to --steps env steps in total");
}

/// Builds the config from the example's defaults, --config and the flags.
inline hympo::AgentConfig make_config(const Options& o, hympo::AgentConfig base) {
  hympo::AgentConfig c = o.config.empty() ? base : load_config(o.config, base);
  c.eval_every = o.eval_every;
  c.eval_episodes = o.periodic_eval_episodes;
  if (o.threaded) c.threaded = true;
  if (!o.out.empty()) {
    std::filesystem::create_directories(o.out);
    c.csv_path = (std::filesystem::path(o.out) / "curve.csv").string();
  }
  if (o.checkpoint_every > 0) {
    if (o.out.empty()) throw hympo::ConfigError("--checkpoint-every needs --out (the checkpoint is <out>/checkpoint.hympo)");
    c.checkpoint_every = o.checkpoint_every;
    c.checkpoint_path = (std::filesystem::path(o.out) / "checkpoint.hympo").string();
  }
  c.validate();
  return c;
}

/// Trains, evaluates, writes --out files and prints the JSON result as the last stdout line.
template <class Env>
int run(const std::string& name, Env& env, Env& eval_env, const hympo::AgentConfig& cfg, const Options& o,
        nlohmann::json extra = nlohmann::json::object()) {
  if (!o.out.empty()) {
    std::ofstream f(std::filesystem::path(o.out) / "config.json");
    f << to_json(cfg).dump(2) << "\n";
  }
  std::fprintf(stderr, "[%s] seed %llu, %lld env steps, %s; agent: policy %zu layers, critic %zu layers, batch %td x %td\n",
               name.c_str(), static_cast<unsigned long long>(o.seed), static_cast<long long>(o.steps),
               cfg.threaded ? "actor+learner threads" : "single thread", cfg.policy.hidden.size(),
               cfg.critic.hidden.size(), cfg.batch_size, cfg.replay.sequence_length);
  // A new agent, or the one in --resume (its learning configuration must match this run's).
  hympo::Agent<Env> agent = o.resume.empty() ? hympo::Agent<Env>(env.spec(), cfg, o.seed) : hympo::Agent<Env>::load(o.resume, &cfg);
  const std::int64_t done = agent.total_env_steps();
  if (!o.resume.empty())
    std::fprintf(stderr, "[%s] resumed from %s at %lld env steps\n", name.c_str(), o.resume.c_str(), static_cast<long long>(done));
  const std::int64_t to_go = o.steps > done ? o.steps - done : 0;
  std::optional<hympo::EvalInfo> first;
  struct Watch {
    double threshold;
    std::optional<hympo::EvalInfo>* first;
    void on_eval(const hympo::EvalInfo& e) {
      if (!first->has_value() && !std::isnan(threshold) && e.mean_return >= threshold) *first = e;
    }
  } watch{o.threshold, &first};
  const hympo::TrainResult r = agent.train(env, eval_env, to_go, watch);
  const double eval_return = agent.evaluate(eval_env, o.eval_episodes);
  nlohmann::json j = extra;
  j["example"] = name;
  j["seed"] = o.seed;
  j["eval_return"] = eval_return;
  j["eval_episodes"] = o.eval_episodes;
  j["env_steps"] = agent.total_env_steps();
  if (!o.resume.empty()) j["resumed_at"] = done;
  j["learner_steps"] = r.learner_steps;
  j["episodes"] = r.episodes;
  j["wall_s"] = r.wall_s;
  j["updates_per_s"] = r.wall_s > 0 ? static_cast<double>(r.learner_steps) / r.wall_s : 0.0;
  j["train_return"] = std::isnan(r.train_return) ? nlohmann::json() : nlohmann::json(r.train_return);
  // A meta-action wrapper's figures (repeat rate, actuator or mode use, ...) for the last
  // evaluation episode.
  nlohmann::json stats = nlohmann::json::object();
  for (const auto& [key, value] : hympo::episode_stats_of(eval_env)) stats[key] = value;
  if (!stats.empty()) j["last_eval_episode"] = stats;
  if (!std::isnan(o.threshold)) {
    j["threshold"] = o.threshold;
    j["first_env_steps_to_threshold"] = first ? nlohmann::json(first->env_steps) : nlohmann::json();
    j["first_wall_s_to_threshold"] = first ? nlohmann::json(first->wall_s) : nlohmann::json();
  }
  if (o.checkpoint_every > 0) agent.save(cfg.checkpoint_path);  // the final state too
  if (!o.out.empty()) {
    std::ofstream f(std::filesystem::path(o.out) / "result.json");
    f << j.dump(2) << "\n";
  }
  std::cout << j.dump() << std::endl;
  return 0;
}

/// main() body: parse, run, and turn hympo errors into one readable line and exit code 2.
template <class F>
int guarded_main(F&& body) {
  try {
    return body();
  } catch (const hympo::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}

}  // namespace hympo_examples
