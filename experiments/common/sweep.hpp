// SPDX-License-Identifier: Apache-2.0
// The driver shared by the experiment programs (hympo_validate, hympo_furuta, ...), compiled
// once (sweep.cpp): for a task and a list of seeds it trains each requested variant (several
// runs at a time, one thread each), then writes per run the agent's CSV curve and the
// sweep's report (report.hpp): curves, plots, results.md and, as the last stdout line, one
// JSON object. Every flag and every variant is checked before the first run starts; a run
// that fails does not discard the others' results (they are reported, the exit code is 1).
#pragma once

#include <hympo/agent/config.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "experiment.hpp"

namespace hympo_examples {

/// What an experiment program supplies: its tasks, how group names expand into variants, how a
/// run is dispatched, and its defaults.
struct SweepSpec {
  std::string program, description;
  std::vector<std::string> tasks;  ///< the first is the default
  std::string default_experiments = "comparison", groups_help = "comparison", default_out = "out/experiment";
  std::int64_t default_steps = 300000, default_eval_every = 10000;
  std::string quick_help;
  std::string quick_experiments;  ///< empty: keep --experiments
  std::string quick_task;         ///< empty: keep --task
  std::int64_t quick_steps = 20000, quick_eval_every = 5000;
  hympo::AgentConfig base = hympo::AgentConfig::small();
  std::function<std::vector<std::string>(const std::string& task, const std::vector<std::string>& names)> expand;
  /// The variants a task has (checked before any run starts).
  std::function<std::vector<std::string>(const std::string& task)> variants_of;
  std::function<RunResult(const RunArgs&)> dispatch;
  std::function<std::string(const std::string& variant)> group_of;  ///< the plot a variant goes into
  std::function<void()> before_threads;                             ///< once, before the worker threads
  /// --evaluate FILE: the task's evaluation protocol run from a policy file of `variant` (as
  /// every run exports to <out>/<task>/runs/<variant>_seed<k>.policy) with PolicyRunner, no
  /// training; returns its figures (e.g. successes, early_terminations, episodes) and must
  /// set "eval_return". Empty: the program has no --evaluate mode.
  /// `record`: --record FILE's path (empty: none), for a program with `can_record`.
  std::function<std::map<std::string, double>(const std::string& file, const std::string& task,
                                              const std::string& variant, std::uint64_t seed, int episodes,
                                              const std::string& record)>
      evaluate;
  /// --record FILE with --evaluate: the evaluation's first episodes written as a recording for
  /// the viewer (include/hympo/io/recording.hpp); the printed figures do not change.
  bool can_record = false;
  bool has_protocol = false;  ///< the program has its own evaluation protocol (--protocol-episodes)
  /// --evaluate FILE also reads the task from the file's name when it is
  /// <task>_<variant>_seed<k>.policy for one of `tasks` (as the committed policies are named);
  /// --task, when given, must agree with it.
  bool task_in_policy_name = false;
  /// --robot NAME: the robots a task runs on, the first the default; each names the suffix its
  /// tasks carry in `tasks` (e.g. {"arm", "-sawyer"}, {"flange", ""}: --task peg-in-hole
  /// --robot flange is "peg-in-hole", with the arm "peg-in-hole-sawyer"). A task given with a
  /// robot's suffix keeps it. Empty: no --robot flag.
  struct Robot {
    std::string name, task_suffix, help;
  };
  std::vector<Robot> robots;
};

/// The task that --task `task` and --robot `robot` (empty: not given) name in `spec`.
std::string robot_task(const SweepSpec& spec, const std::string& task, const std::string& robot);

/// Splits "a,b,c" (empty items dropped).
std::vector<std::string> split_list(const std::string& s);

/// main() of an experiment program.
int run_sweep(int argc, char** argv, const SweepSpec& spec);

}  // namespace hympo_examples
