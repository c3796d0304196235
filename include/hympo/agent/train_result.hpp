/// @file train_result.hpp
/// What train() reports: per episode (EpisodeInfo), per periodic evaluation (EvalInfo), the
/// state of a run as callbacks see it (RunStatus) and the whole call (TrainResult); and the
/// run's own state that checkpoints keep (RunState), so that a resumed run reports what the
/// uninterrupted one does.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "hympo/core/serialize.hpp"
#include "hympo/mpo/stats.hpp"

namespace hympo {

struct EpisodeInfo {
  std::int64_t episode = 0;    ///< 1-based count over the agent's life (resumed runs included)
  std::int64_t env_steps = 0;  ///< the agent's total env steps when it ended
  std::int64_t length = 0;
  double episode_return = 0;
};

struct EvalInfo {
  std::int64_t env_steps = 0;  ///< the agent's total env steps at the evaluation
  std::int64_t learner_steps = 0;
  double wall_s = 0;  ///< since the start of this train() call
  double mean_return = 0;
};

/// A run as the callbacks' on_status/on_end hooks see it.
struct RunStatus {
  std::int64_t env_steps = 0;       ///< the agent's total
  std::int64_t call_env_steps = 0;  ///< this train() call's
  std::int64_t call_target = 0;     ///< this train() call's env_steps argument
  std::int64_t learner_steps = 0;   ///< the learner's total
  std::int64_t call_learner_steps = 0;
  std::int64_t episodes = 0;  ///< the agent's total
  double wall_s = 0;          ///< since the start of this call
  double train_return = std::numeric_limits<double>::quiet_NaN();
  double eval_return = std::numeric_limits<double>::quiet_NaN();
  /// Times in this call so far that a learner step was owed (updates_per_step) and the replay
  /// could be sampled, but replay.max_transition_use held it back: then the limiter, not
  /// updates_per_step, sets the pace (the progress line says so).
  std::int64_t rate_limited = 0;
  mpo::UpdateStats last_stats{};
  /// Distributed runs (hympo::dist): how many learner steps older than the learner's policy
  /// the actors' data was when it arrived, max and mean (-1 / NaN in one process), and the
  /// actors' messages dropped as corrupt or inconsistent.
  std::int64_t policy_lag_max = -1;
  double policy_lag_mean = std::numeric_limits<double>::quiet_NaN();
  std::int64_t dropped_messages = 0;
};

struct TrainResult {
  std::int64_t env_steps = 0;        ///< this call's
  std::int64_t learner_steps = 0;    ///< the learner's total
  std::int64_t episodes = 0;         ///< this call's
  std::int64_t total_env_steps = 0;  ///< the agent's, resumed runs included
  std::int64_t total_episodes = 0;   ///< the agent's, resumed runs included
  double wall_s = 0;
  double train_return = std::numeric_limits<double>::quiet_NaN();  ///< mean of the agent's last 10 episodes
  double eval_return = std::numeric_limits<double>::quiet_NaN();   ///< the latest periodic evaluation
  std::vector<EvalInfo> evals;                                     ///< this call's periodic evaluations
  mpo::UpdateStats last_stats{};
  bool stopped_by_callback = false;
  /// As RunStatus::rate_limited, for the whole call: > 0 means replay.max_transition_use,
  /// not updates_per_step, set the pace at times (learner_steps per env step came out lower).
  std::int64_t rate_limited = 0;
  /// Episodes ended by EpisodeAborted (a robot's safety stop, a timeout): their last good
  /// observation ends the episode in replay, the failed step is not counted.
  std::int64_t aborted_episodes = 0;
  std::string last_abort;  ///< the message of the latest abort
};

/// The counters of an agent's run that outlive a train() call and are checkpointed.
struct RunState {
  static constexpr std::size_t window = 10;  ///< episodes in train_return
  std::int64_t env_steps = 0, episodes = 0;
  std::vector<double> recent;  ///< the returns of the last `window` episodes, oldest first
  double budget = 0;           ///< learner steps owed (single-thread loop)
  double eval_return = std::numeric_limits<double>::quiet_NaN();

  void add_episode(double ret) {
    ++episodes;
    recent.push_back(ret);
    if (recent.size() > window) recent.erase(recent.begin());
  }
  double train_return() const {
    if (recent.empty()) return std::numeric_limits<double>::quiet_NaN();
    double sum = 0;
    for (double v : recent) sum += v;
    return sum / static_cast<double>(recent.size());
  }

  template <class W>
  void save_state(W& w) const {
    w.template put<std::int64_t>(env_steps);
    w.template put<std::int64_t>(episodes);
    w.template put<std::uint64_t>(recent.size());
    for (double v : recent) w.template put<double>(v);
    w.template put<double>(budget);
    w.template put<double>(eval_return);
  }
  template <class R>
  void load_state(R& r) {
    const auto steps = r.template get<std::int64_t>("env step count");
    const auto eps = r.template get<std::int64_t>("episode count");
    const auto n = r.template get<std::uint64_t>("recent returns");
    if (steps < 0 || steps > (std::int64_t{1} << 60)) r.fail("impossible env step count");
    if (eps < 0 || eps > steps) r.fail("impossible episode count (more episodes than env steps)");
    if (n > window || n > static_cast<std::uint64_t>(eps)) r.fail("impossible number of recent returns");
    std::vector<double> rec(static_cast<std::size_t>(n));
    for (double& v : rec) v = r.template get<double>("recent return");
    const double b = r.template get<double>("update budget");
    if (!(b >= 0 && b <= 1e6)) r.fail("impossible update budget");
    eval_return = r.template get<double>("latest evaluation");
    env_steps = steps;
    episodes = eps;
    recent = std::move(rec);
    budget = b;
  }
};

}  // namespace hympo
