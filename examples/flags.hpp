// SPDX-License-Identifier: Apache-2.0
// The example conventions in one small header that the examples share (copy it with one):
// --seed, --steps, --out DIR, --config FILE.json and --quick; a progress line on stderr every
// 2 s (TrainOptions::progress_seconds), a CSV learning curve in DIR/curve.csv, and a last stdout
// line that is one JSON object with eval_return, env_steps, learner_steps and wall_s.
// Needs CLI11 and nlohmann-json (Debian: libcli11-dev nlohmann-json3-dev).
#pragma once

#include <CLI/CLI.hpp>
#include <hympo/hympo.hpp>
#include <hympo/json/config.hpp>

#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <optional>
#include <string>

namespace example {

struct Flags {
  std::uint64_t seed = 1;
  std::int64_t steps = 0;
  std::string out, config;
  bool quick = false;
};

/// Parses the conventions' flags, and the program's own ones that `extra` adds: nullopt to go
/// on, else the exit code (after --help or a bad flag, which CLI11 has explained). `steps` and
/// `quick_steps` are the --steps defaults.
inline std::optional<int> parse(int argc, char** argv, const std::string& what, Flags& f, std::int64_t steps,
                                std::int64_t quick_steps, const std::function<void(CLI::App&)>& extra = {}) {
  CLI::App app(what);
  f.steps = steps;
  app.add_option("--seed", f.seed, "random seed")->capture_default_str();
  app.add_option("--steps", f.steps, "env steps to train")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--out", f.out, "directory for curve.csv and config.json");
  app.add_option("--config", f.config, "JSON file of AgentConfig and TrainOptions fields")->check(CLI::ExistingFile);
  app.add_flag("--quick", f.quick, "a short run (" + std::to_string(quick_steps) + " env steps)");
  if (extra) extra(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (f.quick && app.count("--steps") == 0) f.steps = quick_steps;
  return std::nullopt;
}

/// --config applied to `cfg` and `o` (strictly: an unknown key is an error), and the run's files
/// under --out: the learning curve and the configuration used.
inline void apply(const Flags& f, hympo::AgentConfig& cfg, hympo::TrainOptions& o) {
  if (!f.config.empty()) hympo::load_config(f.config, cfg, o);
  if (f.out.empty()) return;
  std::filesystem::create_directories(f.out);
  o.csv_path = (std::filesystem::path(f.out) / "curve.csv").string();
  std::ofstream(std::filesystem::path(f.out) / "config.json") << hympo::config_to_json(cfg, o).dump(2) << "\n";
}

/// The last stdout line: `extra` with the run's figures.
inline void print_result(hympo::Json extra, double eval_return, const hympo::TrainResult& r) {
  extra["eval_return"] = eval_return;
  extra["env_steps"] = r.env_steps;
  extra["learner_steps"] = r.learner_steps;
  extra["wall_s"] = r.wall_s;
  extra["rate_limited"] = r.rate_limited;  // > 0: replay.max_transition_use set the pace
  std::cout << extra.dump() << std::endl;
}

/// main() of an example: runs `run(argc, argv)` and reports an error (a bad config file, an
/// environment's NaN, a full disk) as one line on stderr with exit code 2, not as an abort.
inline int guarded(int (*run)(int, char**), int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << std::endl;
    return 2;
  }
}

}  // namespace example
