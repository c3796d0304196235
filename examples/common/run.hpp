// SPDX-License-Identifier: Apache-2.0
// What the single-run example programs share: the flags (cli.hpp), one run (experiment.hpp),
// the files in --out (config.json, curve.csv, result.json, checkpoint.hympo) and the last
// stdout line: one JSON object.
#pragma once

#include <hympo/hympo.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include "cli.hpp"
#include "config_json.hpp"
#include "experiment.hpp"
#include "report.hpp"

namespace hympo_examples {

/// The run of a single-run program from its flags.
inline RunArgs make_args(const Options& o, const hympo::AgentConfig& base) {
  RunArgs a;
  a.seed = o.seed;
  a.steps = o.steps;
  a.final_eval_episodes = o.eval_episodes;
  a.config = base;
  if (!o.config.empty()) load_config(o.config, a.config, a.options);
  if (o.threaded) a.options.threaded = true;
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

/// Trains, evaluates, writes --out files and prints the JSON result as the last stdout line.
template <class Env>
int run(const std::string& name, Env& env, Env& eval_env, const RunArgs& args, const Options& o,
        nlohmann::json extra = nlohmann::json::object()) {
  if (!o.out.empty()) write_file(std::filesystem::path(o.out) / "config.json", to_json(args.config, args.options).dump(2) + "\n");
  std::fprintf(stderr, "[%s] seed %llu, %lld env steps, %s; agent: policy %zu layers, critic %zu layers, batch %td x %td\n",
               name.c_str(), static_cast<unsigned long long>(o.seed), static_cast<long long>(o.steps),
               args.options.threaded ? "actor+learner threads" : "single thread", args.config.policy.hidden.size(),
               args.config.critic.hidden.size(), args.config.batch_size, args.config.replay.sequence_length);
  const RunResult r = run_experiment(env, eval_env, args);
  if (r.resumed_at >= 0)
    std::fprintf(stderr, "[%s] resumed from %s at %lld env steps\n", name.c_str(), o.resume.c_str(),
                 static_cast<long long>(r.resumed_at));
  nlohmann::json j = extra;
  j["example"] = name;
  j["seed"] = o.seed;
  j["eval_return"] = r.final_return;
  j["eval_episodes"] = o.eval_episodes;
  j["env_steps"] = r.env_steps;
  if (r.resumed_at >= 0) j["resumed_at"] = r.resumed_at;
  j["learner_steps"] = r.learner_steps;
  j["episodes"] = r.episodes;
  j["wall_s"] = r.wall_s;
  j["updates_per_s"] = r.wall_s > 0 ? static_cast<double>(r.train.learner_steps) / r.wall_s : 0.0;
  j["train_return"] = std::isnan(r.train.train_return) ? nlohmann::json() : nlohmann::json(r.train.train_return);
  // A meta-action wrapper's figures (repeat rate, actuator or mode use, ...) for the last
  // evaluation episode.
  nlohmann::json stats = nlohmann::json::object();
  for (const auto& [key, value] : r.last_episode) stats[key] = value;
  if (!stats.empty()) j["last_eval_episode"] = stats;
  if (!std::isnan(o.threshold)) {
    j["threshold"] = o.threshold;
    j["first_env_steps_to_threshold"] = r.first_at_threshold ? nlohmann::json(r.first_at_threshold->env_steps) : nlohmann::json();
    j["first_wall_s_to_threshold"] = r.first_at_threshold ? nlohmann::json(r.first_at_threshold->wall_s) : nlohmann::json();
  }
  if (!o.out.empty()) write_file(std::filesystem::path(o.out) / "result.json", j.dump(2) + "\n");
  std::cout << j.dump() << std::endl;
  if (!std::cout) throw hympo::IoError("writing the result to stdout failed");
  return 0;
}

}  // namespace hympo_examples
