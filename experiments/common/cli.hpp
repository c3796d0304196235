// SPDX-License-Identifier: Apache-2.0
// The flags every example program shares, defined once (cli.cpp, compiled once: CLI11 is
// not parsed by the programs' own translation units): --seed --steps --out --config --quick
// --eval-episodes --eval-every --periodic-eval-episodes --threaded --learner-threads
// --checkpoint-every --resume
// (the experiment programs add --seeds, --task, --experiments and --jobs in sweep.cpp). Every
// value is checked when parsed, before any work.
#pragma once

#include <hympo/agent/config.hpp>
#include <hympo/spaces/spec.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace hympo_examples {

struct RunArgs;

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
  int learner_threads = -1;           ///< --learner-threads (-1: not given)
  double threshold = std::nan("");    ///< report the env steps of the first periodic eval >= this
  std::int64_t checkpoint_every = 0;  ///< write the checkpoint at episode ends every N env steps
  std::string resume;                 ///< continue from this checkpoint up to --steps in total
};

/// A single-run program's command line: the shared flags plus its own.
class Flags {
 public:
  Flags(const std::string& description, Options& o);
  ~Flags();
  Flags& option(const std::string& name, std::string& v, const std::string& help,
                const std::vector<std::string>& choices = {});
  Flags& option(const std::string& name, int& v, const std::string& help, const std::vector<int>& choices = {});
  Flags& flag(const std::string& name, bool& v, const std::string& help);
  /// Parses and checks the shared flags (e.g. --checkpoint-every needs --out), creating --out.
  /// Returns the exit code when the program should stop now (--help: 0, a bad flag: non-zero),
  /// else -1.
  int parse(int argc, char** argv);
  bool given(const std::string& name) const;
  CLI::App& app();  ///< for a program's own CLI11 options (the robot bridge's)

 private:
  std::unique_ptr<CLI::App> app_;
  Options& o_;
};

/// The run of a single-run program from its flags and its default configuration: --config
/// applied (strict), the run options, the files in --out. Throws ConfigError.
RunArgs make_args(const Options& o, const hympo::AgentConfig& base);

/// main() body: run, and turn errors into one readable line and exit code 2.
template <class F>
int guarded_main(F&& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}

/// --evaluate with a policy file: warns on stderr when the environment the file was trained on
/// has another name than the task's (its shape is checked when the file loads). A hard error
/// would refuse policies committed before a task was renamed (goal-kick-xy's was trained as
/// "goal"), so this names both and goes on.
inline void warn_if_other_task(const hympo::SpaceSpec& trained, const hympo::SpaceSpec& task, const std::string& file) {
  if (trained.name != task.name)
    std::fprintf(stderr, "warning: --evaluate %s: the policy was trained on \"%s\", this task is \"%s\"\n",
                 file.c_str(), trained.name.c_str(), task.name.c_str());
}

}  // namespace hympo_examples
