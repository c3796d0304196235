// SPDX-License-Identifier: Apache-2.0
// A run's arguments and result (RunArgs, RunResult): what the flags (cli.cpp) fill in and the
// reports (report.cpp) write out, without the agent's headers, so that those two files do not
// parse the learner (experiment.hpp runs it).
#pragma once

#include <hympo/agent/config.hpp>
#include <hympo/agent/options.hpp>
#include <hympo/agent/train_result.hpp>
#include <hympo/meta/common.hpp>

#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace hympo_examples {

struct RunArgs {
  std::string task;     ///< e.g. cartpole-swingup, furuta-sparse-back
  std::string variant;  ///< e.g. continuous, hybrid, discrete, bins<K>, argmax<K>, attention, repeat
  std::uint64_t seed = 1;
  std::int64_t steps = 100000;   ///< env steps in total (a resumed run trains the rest)
  int final_eval_episodes = 20;  ///< after training
  hympo::AgentConfig config;
  hympo::TrainOptions options;      ///< eval_every, eval_episodes, threaded, progress, csv and checkpoint paths
  std::string resume_path;          ///< continue from this checkpoint (empty: a new run)
  double threshold = std::nan("");  ///< report the first periodic evaluation >= this
  bool time_learner_step = false;   ///< measure the learner step on a synthetic batch (the sweeps' table)
  std::string policy_path;          ///< export the final policy here (Agent::export_policy; empty: none)
  int protocol_episodes = 100;      ///< episodes of a task's own evaluation protocol (peg-in-hole, lift)
  /// Where the final evaluation protocol writes its first episodes as a recording for the viewer
  /// (--record in a training sweep, for a program with SweepSpec::can_record; empty: none).
  std::string record_path;
};

struct RunResult {
  std::vector<hympo::EvalInfo> curve;
  double final_return = 0;
  hympo::TrainResult train;
  std::int64_t env_steps = 0, learner_steps = 0, episodes = 0, resumed_at = -1;
  double wall_s = 0;
  int learner_threads = 1;    ///< threads of each learner step (TrainOptions::learner_threads)
  double learner_step_s = 0;  ///< median wall time of one learner step (synthetic batch, same config)
  std::optional<hympo::EvalInfo> first_at_threshold;
  hympo::EpisodeStats last_episode;
  std::string space;                      ///< the agent's action space, e.g. "c0;d3"
  std::map<std::string, double> metrics;  ///< a task's own evaluation figures (e.g. successes)
};

}  // namespace hympo_examples
