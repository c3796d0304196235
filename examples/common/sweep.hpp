// SPDX-License-Identifier: Apache-2.0
// The driver shared by the experiment programs (hympo_validate, hympo_furuta, ...): for a task
// and a list of seeds it trains each requested variant (several runs at a time, one thread
// each), then writes per run the agent's CSV curve, per task a CSV of all evaluation curves,
// one PNG per experiment group (gnuplot: mean over seeds with a min/max band), a markdown table
// (results.md) and, as the last stdout line, one JSON object.
#pragma once

#include <CLI/CLI.hpp>
#include <hympo/hympo.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "config_json.hpp"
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
  std::function<RunResult(const RunArgs&)> dispatch;
  std::function<std::string(const std::string& variant)> group_of;  ///< the plot a variant goes into
  std::function<void()> before_threads;                               ///< once, before the worker threads
};

namespace sweep_detail {
namespace fs = std::filesystem;

inline std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}


struct Summary {
  double mean = 0, lo = 0, hi = 0;
};
inline Summary summarise(const std::vector<double>& v) {
  Summary s{0, v.empty() ? 0 : v[0], v.empty() ? 0 : v[0]};
  for (double x : v) {
    s.mean += x / static_cast<double>(v.size());
    s.lo = std::min(s.lo, x);
    s.hi = std::max(s.hi, x);
  }
  return s;
}

// gnuplot script: one line per variant (mean over seeds) with a min/max band.
inline bool plot(const fs::path& dir, const std::string& task, const std::string& group,
          const std::vector<std::string>& variants) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) return false;
  const fs::path gp = dir / (group + ".gp");
  std::ofstream f(gp);
  f << "set terminal pngcairo size 900,560\nset output '" << (dir / (group + ".png")).string() << "'\n";
  f << "set title '" << task << ": " << group << " (mean over seeds, band = min/max)'\n";
  f << "set xlabel 'environment steps'\nset ylabel 'evaluation return'\nset key bottom right\nset datafile separator ','\n";
  f << "plot ";
  for (std::size_t i = 0; i < variants.size(); ++i) {
    const std::string data = (dir / ("band_" + variants[i] + ".csv")).string();
    if (i) f << ", \\\n     ";
    f << "'" << data << "' using 1:3:4 with filledcurves fs transparent solid 0.2 noborder lc " << i + 1
      << " notitle, '" << data << "' using 1:2 with lines lw 2 lc " << i + 1 << " title '" << variants[i] << "'";
  }
  f << "\n";
  f.close();
  const std::string cmd = "gnuplot '" + gp.string() + "' 2>/dev/null";
  return std::system(cmd.c_str()) == 0;
}

}  // namespace sweep_detail

/// Splits "a,b,c" (empty items dropped).
inline std::vector<std::string> split_list(const std::string& s) { return sweep_detail::split(s); }

/// main() of an experiment program.
inline int run_sweep(int argc, char** argv, const SweepSpec& spec) {
  namespace fs = std::filesystem;
  using sweep_detail::split;
  using sweep_detail::summarise;
  using sweep_detail::Summary;
  using sweep_detail::plot;
  try {
    CLI::App app{spec.program + ": " + spec.description};
    std::string task = spec.tasks.front(), experiments = spec.default_experiments, seeds_arg = "1,2,3", out = spec.default_out;
    std::string config;
    std::int64_t steps = spec.default_steps, eval_every = spec.default_eval_every;
    std::uint64_t seed = 0;
    int jobs = 2, eval_episodes = 5, final_episodes = 20;  // periodic / final evaluation episodes
    bool quick = false;
    std::string task_list;
    for (const auto& t : spec.tasks) task_list += (task_list.empty() ? "" : ", ") + t;
    app.add_option("--task", task, task_list)
        ->check(CLI::IsMember(spec.tasks))
        ->capture_default_str();
    app.add_option("--experiments", experiments, "comma list of groups (" + spec.groups_help + ") and variants")
        ->capture_default_str();
    app.add_option("--seeds", seeds_arg, "comma list of seeds")->capture_default_str();
    app.add_option("--seed", seed, "a single seed (overrides --seeds)");
    app.add_option("--steps", steps, "environment steps per run")->capture_default_str();
    app.add_option("--eval-every", eval_every, "env steps between evaluations")->capture_default_str();
    app.add_option("--periodic-eval-episodes", eval_episodes, "episodes per periodic evaluation")->capture_default_str();
    app.add_option("--eval-episodes", final_episodes, "episodes of the final evaluation (policy mode)")->capture_default_str();
    app.add_option("--jobs", jobs, "runs trained at the same time (one thread each)")->capture_default_str();
    app.add_option("--out", out, "output directory")->capture_default_str();
    app.add_option("--config", config, "JSON file overriding AgentConfig fields");
    app.add_flag("--quick", quick, spec.quick_help);
    std::int64_t checkpoint_every = 0;
    std::string resume;
    app.add_option("--checkpoint-every", checkpoint_every,
                   "write <out>/<task>/runs/<variant>_seed<k>.hympo at the first episode end after every N env steps")
        ->check(CLI::NonNegativeNumber);
    app.add_option("--resume", resume,
                   "continue up to --steps: a checkpoint file (one run only), or an --out directory of an earlier "
                   "sweep (each run from its own checkpoint there, when it has one)");
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e);
    }
    if (quick) {
      if (app.count("--steps") == 0) steps = spec.quick_steps;
      if (app.count("--experiments") == 0 && !spec.quick_experiments.empty()) experiments = spec.quick_experiments;
      if (app.count("--task") == 0 && !spec.quick_task.empty()) task = spec.quick_task;
      if (app.count("--seeds") == 0 && app.count("--seed") == 0) seeds_arg = "1";
      if (app.count("--eval-every") == 0) eval_every = spec.quick_eval_every;
      if (app.count("--eval-episodes") == 0) final_episodes = 5;
    }
    std::vector<std::uint64_t> seeds;
    if (seed) seeds.push_back(seed);
    else for (const auto& s : split(seeds_arg)) seeds.push_back(std::stoull(s));
    const std::vector<std::string> variants = spec.expand(task, split(experiments));
    if (variants.empty() || seeds.empty()) throw hympo::ConfigError(spec.program + ": no variants or no seeds");
    if (jobs < 1) throw hympo::ConfigError(spec.program + ": --jobs must be >= 1");

    hympo::AgentConfig base = spec.base;
    base.progress_seconds = 0;  // one line per finished run instead (runs share stderr)
    if (!config.empty()) base = hympo_examples::load_config(config, base);
    base.validate();

    const fs::path dir = fs::path(out) / task;
    fs::create_directories(dir / "runs");
    { std::ofstream f(dir / "config.json"); f << hympo_examples::to_json(base).dump(2) << "\n"; }

    struct Job {
      std::string variant;
      std::uint64_t seed;
      RunResult result;
      std::string error;
    };
    std::vector<Job> queue;
    for (const auto& v : variants)
      for (auto s : seeds) queue.push_back({v, s, {}, {}});
    if (!resume.empty() && !fs::is_directory(resume)) {
      if (!fs::exists(resume)) throw hympo::ConfigError(spec.program + ": --resume " + resume + ": no such file or directory");
      if (queue.size() != 1)
        throw hympo::ConfigError(spec.program + ": --resume FILE continues one run; this sweep has " +
                                 std::to_string(queue.size()) + " (give one variant and one seed, or an --out directory)");
    }
    auto run_file = [&](const fs::path& root, const Job& j) {
      return (root / task / "runs" / (j.variant + "_seed" + std::to_string(j.seed) + ".hympo")).string();
    };
    if (spec.before_threads) spec.before_threads();  // e.g. Box2D's lazy global init
    std::atomic<std::size_t> next{0};
    std::mutex io;
    const auto t0 = std::chrono::steady_clock::now();
    auto worker = [&] {
      for (std::size_t i; (i = next.fetch_add(1)) < queue.size();) {
        Job& j = queue[i];
        RunArgs a;
        a.task = task;
        a.variant = j.variant;
        a.seed = j.seed;
        a.steps = steps;
        a.eval_every = eval_every;
        a.eval_episodes = eval_episodes;
        a.final_eval_episodes = final_episodes;
        a.config = base;
        a.csv_path = (dir / "runs" / (j.variant + "_seed" + std::to_string(j.seed) + ".csv")).string();
        a.checkpoint_every = checkpoint_every;
        a.checkpoint_path = run_file(out, j);
        if (!resume.empty()) {
          if (!fs::is_directory(resume)) a.resume_path = resume;
          else if (fs::exists(run_file(resume, j))) a.resume_path = run_file(resume, j);
        }
        try {
          j.result = spec.dispatch(a);
        } catch (const std::exception& e) {
          j.error = e.what();
        }
        std::lock_guard<std::mutex> lock(io);
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (j.error.empty())
          std::fprintf(stderr, "[%s %s] %zu/%zu %s seed %llu: final eval %.1f, %lld env steps, %.0f s (elapsed %.0f s)\n",
                       spec.program.c_str(), task.c_str(), i + 1, queue.size(), j.variant.c_str(), static_cast<unsigned long long>(j.seed),
                       j.result.final_return, static_cast<long long>(j.result.env_steps), j.result.wall_s, el);
        else
          std::fprintf(stderr, "[%s %s] %s seed %llu failed: %s\n", spec.program.c_str(), task.c_str(), j.variant.c_str(),
                       static_cast<unsigned long long>(j.seed), j.error.c_str());
      }
    };
    std::vector<std::thread> pool;
    for (int k = 0; k < std::min<int>(jobs, static_cast<int>(queue.size())); ++k) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
    for (const auto& j : queue)
      if (!j.error.empty()) throw hympo::Error(spec.program + ": " + j.variant + " seed " + std::to_string(j.seed) + ": " + j.error);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    // Curves: all runs in one CSV, and per variant the mean / min / max over seeds at each
    // evaluation point (the seeds of a variant evaluate at the same env steps).
    std::ofstream curves(dir / "curves.csv");
    curves << "variant,seed,env_steps,mean_return\n";
    for (const auto& j : queue)
      for (const auto& e : j.result.curve) curves << j.variant << "," << j.seed << "," << e.env_steps << "," << e.mean_return << "\n";
    for (const auto& v : variants) {
      std::ofstream band(dir / ("band_" + v + ".csv"));
      std::map<std::int64_t, std::vector<double>> at;
      for (const auto& j : queue)
        if (j.variant == v)
          for (const auto& e : j.result.curve) at[e.env_steps].push_back(e.mean_return);
      for (const auto& [x, ys] : at) {
        const Summary s = summarise(ys);
        band << x << "," << s.mean << "," << s.lo << "," << s.hi << "\n";
      }
    }
    std::map<std::string, std::vector<std::string>> groups;
    for (const auto& v : variants) groups[spec.group_of ? spec.group_of(v) : std::string("all")].push_back(v);
    std::vector<std::string> plots;
    for (const auto& [g, vs] : groups)
      if (plot(dir, task, g, vs)) plots.push_back((dir / (g + ".png")).string());

    // Table and JSON.
    nlohmann::json results = nlohmann::json::object();
    std::ofstream md(dir / "results.md");
    md << "# " << task << "\n\n" << steps << " env steps per run, seeds";
    for (auto s : seeds) md << " " << s;
    md << "; final evaluation " << final_episodes << " episodes (policy mode); AgentConfig::small() with "
       << base.warmup_steps << " warm-up steps.\n\n";
    md << "| variant | space | final return mean | min | max | best periodic eval (mean over seeds) | learner step (ms) | updates/s | last eval episode |\n";
    md << "|---|---|---|---|---|---|---|---|---|\n";
    std::int64_t env_total = 0, learner_total = 0;
    for (const auto& v : variants) {
      std::vector<double> finals, step_ms, ups;
      std::map<std::int64_t, std::vector<double>> at;
      std::string space, stats;
      for (const auto& j : queue) {
        if (j.variant != v) continue;
        finals.push_back(j.result.final_return);
        step_ms.push_back(1e3 * j.result.learner_step_s);
        ups.push_back(j.result.wall_s > 0 ? static_cast<double>(j.result.learner_steps) / j.result.wall_s : 0.0);
        space = j.result.space;
        for (const auto& e : j.result.curve) at[e.env_steps].push_back(e.mean_return);
        env_total += j.result.env_steps;
        learner_total += j.result.learner_steps;
        stats.clear();
        for (const auto& [k, x] : j.result.last_episode) {
          char buf[64];
          std::snprintf(buf, sizeof buf, "%s%s %.2f", stats.empty() ? "" : ", ", k.c_str(), x);
          stats += buf;
        }
      }
      double best = -1e300;
      for (const auto& [x, ys] : at) best = std::max(best, summarise(ys).mean);
      const Summary f = summarise(finals), sm = summarise(step_ms), u = summarise(ups);
      char best_s[32] = "-";
      if (!at.empty()) std::snprintf(best_s, sizeof best_s, "%.1f", best);
      char row[512];
      std::snprintf(row, sizeof row, "| %s | %s | %.1f | %.1f | %.1f | %s | %.2f | %.0f | %s |\n", v.c_str(),
                    space.c_str(), f.mean, f.lo, f.hi, best_s, sm.mean, u.mean, stats.c_str());
      md << row;
      results[v] = {{"final_mean", f.mean}, {"final_min", f.lo}, {"final_max", f.hi},
                    {"best_periodic", at.empty() ? nlohmann::json() : nlohmann::json(best)},
                    {"learner_step_ms", sm.mean}, {"updates_per_s", u.mean}, {"space", space}};
    }
    // A task's own evaluation figures (e.g. peg-in-hole successes), one row per run.
    std::vector<std::string> metric_keys;
    for (const auto& j : queue)
      for (const auto& [k, x] : j.result.metrics)
        if (std::find(metric_keys.begin(), metric_keys.end(), k) == metric_keys.end()) metric_keys.push_back(k);
    if (!metric_keys.empty()) {
      md << "\n| variant | seed |";
      for (const auto& k : metric_keys) md << " " << k << " |";
      md << "\n|---|---|";
      for (std::size_t i = 0; i < metric_keys.size(); ++i) md << "---|";
      md << "\n";
      for (const auto& j : queue) {
        md << "| " << j.variant << " | " << j.seed << " |";
        for (const auto& k : metric_keys) {
          const auto it = j.result.metrics.find(k);
          char buf[32] = "-";
          if (it != j.result.metrics.end()) std::snprintf(buf, sizeof buf, "%.4g", it->second);
          md << " " << buf << " |";
        }
        md << "\n";
      }
      for (const auto& v : variants) {
        nlohmann::json m = nlohmann::json::object();
        for (const auto& k : metric_keys) {
          std::vector<double> xs;
          for (const auto& j : queue)
            if (j.variant == v && j.result.metrics.count(k)) xs.push_back(j.result.metrics.at(k));
          if (!xs.empty()) m[k] = summarise(xs).mean;
        }
        results[v]["metrics"] = m;
      }
    }
    md << "\nPlots: ";
    for (const auto& p : plots) md << fs::path(p).filename().string() << " ";
    md << "\n";
    std::fprintf(stderr, "[%s %s] wrote %s (results.md, curves.csv, %zu plots)\n", spec.program.c_str(), task.c_str(), dir.string().c_str(),
                 plots.size());
    nlohmann::json j{{"example", spec.program},
                     {"task", task},
                     {"eval_return", results[variants.front()]["final_mean"]},
                     {"eval_variant", variants.front()},
                     {"env_steps", env_total},
                     {"learner_steps", learner_total},
                     {"wall_s", wall},
                     {"results", results}};
    { std::ofstream f(dir / "result.json"); f << j.dump(2) << "\n"; }
    std::cout << j.dump() << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}

}  // namespace hympo_examples
