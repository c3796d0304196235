// SPDX-License-Identifier: Apache-2.0
// One training run of an experiment program (hympo_validate, hympo_furuta, ...): an environment type (a task, possibly wrapped in meta
// actions), a seed and a step budget in; the periodic evaluation curve, the final evaluation,
// the last evaluation episode's wrapper figures and the learner-step time out.
#pragma once

#include <hympo/hympo.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace hympo_examples {

struct RunArgs {
  std::string task;     ///< e.g. cartpole-swingup, furuta-sparse-back
  std::string variant;  ///< e.g. continuous, hybrid, discrete, bins<K>, argmax<K>, attention, repeat
  std::uint64_t seed = 1;
  std::int64_t steps = 100000;
  std::int64_t eval_every = 10000;
  int eval_episodes = 5;         ///< per periodic evaluation
  int final_eval_episodes = 20;  ///< after training
  hympo::AgentConfig config;
  std::string csv_path;  ///< the agent's learning curve (empty: none)
  std::int64_t checkpoint_every = 0;  ///< write checkpoint_path at episode ends every N env steps
  std::string checkpoint_path;
  std::string resume_path;  ///< continue from this checkpoint up to `steps` in total (empty: a new run)
};

struct RunResult {
  std::vector<hympo::EvalInfo> curve;
  double final_return = 0;
  std::int64_t env_steps = 0, learner_steps = 0;
  double wall_s = 0;
  double learner_step_s = 0;  ///< median wall time of one learner step (synthetic batch, same config)
  hympo::EpisodeStats last_episode;
  std::string space;  ///< the agent's action space, e.g. "c0;d3"
  std::map<std::string, double> metrics;  ///< a task's own evaluation figures (e.g. successes)
};

/// No task-specific evaluation after training.
struct NoExtraEval {
  template <class Agent, class Env>
  void operator()(Agent&, Env&, RunResult&) const {}
};

/// Median time of one learner step for `Space` at the agent's batch and network sizes, on a
/// synthetic batch (observations ~ N(0, 1), actions uniform): what the bin sweep compares.
template <class Space>
double time_learner_step(const hympo::EnvSpec& spec, const hympo::AgentConfig& cfg, int steps = 30) {
  hympo::Learner<Space> learner(spec, cfg.mpo, cfg.policy, cfg.critic, 7);
  hympo::SequenceBatch<Space> batch;
  batch.resize(spec.observation_dims, cfg.batch_size, cfg.replay.sequence_length);
  hympo::Rng rng(11);
  for (hympo::Index i = 0; i < batch.observations.size(); ++i)
    batch.observations.data()[i] = static_cast<float>(rng.normal());
  for (hympo::Index c = 0; c < batch.actions.cols(); ++c) {
    for (int d = 0; d < Space::continuous_dims; ++d)
      batch.actions.continuous(d, c) = static_cast<float>(rng.uniform(spec.action_low(d), spec.action_high(d)));
    for (int d = 0; d < Space::discrete_dims; ++d)
      batch.actions.discrete(d, c) =
          static_cast<int>(rng.uniform_int(static_cast<std::uint64_t>(Space::choices[static_cast<std::size_t>(d)])));
    batch.rewards(c) = static_cast<float>(rng.uniform());
    batch.discounts(c) = 1.0f;
    batch.behaviour_log_probs(c) = -1.0f;
  }
  for (int i = 0; i < 3; ++i) learner.step(batch);
  std::vector<double> t;
  for (int i = 0; i < steps; ++i) {
    const auto a = std::chrono::steady_clock::now();
    learner.step(batch);
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
  }
  std::nth_element(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(t.size() / 2), t.end());
  return t[t.size() / 2];
}

/// Trains `env`'s agent for args.steps with periodic evaluations, then evaluates the policy
/// mode for args.final_eval_episodes; `extra(agent, eval_env, result)` may add the task's own
/// evaluation figures to result.metrics.
template <class Env, class Extra = NoExtraEval>
RunResult run_experiment(Env env, const RunArgs& args, Extra extra = {}) {
  hympo::AgentConfig cfg = args.config;
  cfg.eval_every = args.eval_every;
  cfg.eval_episodes = args.eval_episodes;
  cfg.csv_path = args.csv_path;
  if (args.checkpoint_every > 0) {
    cfg.checkpoint_every = args.checkpoint_every;
    cfg.checkpoint_path = args.checkpoint_path;
  }
  Env eval_env = env;
  RunResult out;
  out.space = hympo::space_signature<typename Env::action_space>();
  out.learner_step_s = time_learner_step<typename Env::action_space>(env.spec(), cfg);
  // A resumed run's curve holds the evaluations after the resume point.
  hympo::Agent<Env> agent = args.resume_path.empty() ? hympo::Agent<Env>(env.spec(), cfg, args.seed)
                                                     : hympo::Agent<Env>::load(args.resume_path, &cfg);
  const std::int64_t to_go = std::max<std::int64_t>(0, args.steps - agent.total_env_steps());
  const hympo::TrainResult r = agent.train(env, eval_env, to_go);
  if (args.checkpoint_every > 0) agent.save(args.checkpoint_path);  // the final state too
  out.curve = r.evals;
  out.final_return = agent.evaluate(eval_env, args.final_eval_episodes);
  out.last_episode = hympo::episode_stats_of(eval_env);
  extra(agent, eval_env, out);
  out.env_steps = agent.total_env_steps();
  out.learner_steps = r.learner_steps;
  out.wall_s = r.wall_s;
  return out;
}

}  // namespace hympo_examples
