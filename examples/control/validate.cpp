// SPDX-License-Identifier: Apache-2.0
// hympo_validate: the paper's validation experiments (section 5.1 and appendix) at CPU scale.
// For a task and a list of seeds it trains each requested variant, then writes per run the
// agent's CSV curve, per task a CSV of all evaluation curves, one PNG per experiment group
// (gnuplot: mean over seeds with a min/max band), a markdown table (results.md) and, as the
// last stdout line, one JSON object.
//
//   hympo_validate --task cartpole-swingup --experiments comparison,bins,argmax,repeat --seeds 1,2,3
//   hympo_validate --quick       (cartpole swing-up, continuous vs discrete, 1 seed, 20k steps)
//
// Variants: continuous (MPO), discrete / hybrid (Discretize<..., 3>), bins3..bins61,
// argmax3..argmax61 (ArgmaxRelax<Discretize<..., K>>), repeat (ActOrRepeat); for the reacher
// also hybrid (wrist discretized) and attention (ActionAttention); swimmer6 has continuous,
// hybrid (last two motors discretized), attention and repeat; the acrobot has continuous,
// discrete and repeat; for the lunar lander: hybrid (native), argmax, repeat. Groups:
// comparison, bins, argmax.
#include <CLI/CLI.hpp>
#include <hympo/hympo.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../common/config_json.hpp"
#include "box2d_world.hpp"
#include "experiment.hpp"

namespace fs = std::filesystem;
using control::RunArgs;
using control::RunResult;

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::vector<std::string> expand(const std::string& task, const std::vector<std::string>& names) {
  const bool lander = task == "lunar-lander", reacher = task == "reacher-easy", swimmer = task == "swimmer6";
  std::vector<std::string> v;
  auto add = [&](const std::string& x) {
    if (std::find(v.begin(), v.end(), x) == v.end()) v.push_back(x);
  };
  for (const auto& n : names) {
    if (n == "comparison") {
      if (lander) add("hybrid");
      else if (reacher) for (const char* x : {"continuous", "hybrid", "discrete"}) add(x);
      else if (swimmer) for (const char* x : {"continuous", "hybrid"}) add(x);
      else for (const char* x : {"continuous", "discrete"}) add(x);
    } else if (n == "bins") {
      for (const char* x : {"bins3", "bins11", "bins21", "bins61"}) add(x);
    } else if (n == "argmax") {
      if (lander) add("argmax");
      else for (const char* x : {"argmax3", "argmax61"}) add(x);
    } else {
      add(n);
    }
  }
  return v;
}

RunResult dispatch(const RunArgs& a) {
  if (a.task == "lunar-lander") return control::run_lander(a);
  if (a.task == "reacher-easy") return control::run_reacher(a);
  if (a.task == "acrobot-swingup") return control::run_acrobot(a);
  if (a.task == "swimmer6") return control::run_swimmer(a);
  if (a.variant.rfind("bins", 0) == 0 && a.task.rfind("cartpole", 0) == 0) return control::run_cartpole_bins(a);
  if (a.variant.rfind("argmax", 0) == 0 && a.task.rfind("cartpole", 0) == 0) return control::run_cartpole_argmax(a);
  return control::run_cartpole(a);
}

std::string group_of(const std::string& variant) {
  if (variant.rfind("bins", 0) == 0) return "bins";
  if (variant.rfind("argmax", 0) == 0) return "argmax";
  if (variant == "repeat" || variant == "attention") return "meta";
  return "comparison";
}

struct Summary {
  double mean = 0, lo = 0, hi = 0;
};
Summary summarise(const std::vector<double>& v) {
  Summary s{0, v.empty() ? 0 : v[0], v.empty() ? 0 : v[0]};
  for (double x : v) {
    s.mean += x / static_cast<double>(v.size());
    s.lo = std::min(s.lo, x);
    s.hi = std::max(s.hi, x);
  }
  return s;
}

// gnuplot script: one line per variant (mean over seeds) with a min/max band.
bool plot(const fs::path& dir, const std::string& task, const std::string& group,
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

}  // namespace

int main(int argc, char** argv) {
  try {
    CLI::App app{"hympo_validate: the paper's validation experiments on Box2D tasks"};
    std::string task = "cartpole-swingup", experiments = "comparison", seeds_arg = "1,2,3", out = "out/validate";
    std::string config;
    std::int64_t steps = 300000, eval_every = 10000;
    std::uint64_t seed = 0;
    int jobs = 2, eval_episodes = 5, final_episodes = 20;  // periodic / final evaluation episodes
    bool quick = false;
    app.add_option("--task", task, "cartpole-swingup, cartpole-balance, acrobot-swingup, reacher-easy, swimmer6 or lunar-lander")
        ->check(CLI::IsMember({"cartpole-swingup", "cartpole-balance", "acrobot-swingup", "reacher-easy", "swimmer6", "lunar-lander"}))
        ->capture_default_str();
    app.add_option("--experiments", experiments, "comma list of groups (comparison, bins, argmax) and variants")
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
    app.add_flag("--quick", quick, "cartpole swing-up, continuous vs discrete, seed 1, 20k steps (a few minutes)");
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e);
    }
    if (quick) {
      if (app.count("--steps") == 0) steps = 20000;
      if (app.count("--seeds") == 0 && app.count("--seed") == 0) seeds_arg = "1";
      if (app.count("--eval-every") == 0) eval_every = 5000;
      if (app.count("--eval-episodes") == 0) final_episodes = 5;
    }
    std::vector<std::uint64_t> seeds;
    if (seed) seeds.push_back(seed);
    else for (const auto& s : split(seeds_arg)) seeds.push_back(std::stoull(s));
    const std::vector<std::string> variants = expand(task, split(experiments));
    if (variants.empty() || seeds.empty()) throw hympo::ConfigError("hympo_validate: no variants or no seeds");
    if (jobs < 1) throw hympo::ConfigError("hympo_validate: --jobs must be >= 1");

    hympo::AgentConfig base = hympo::AgentConfig::small();
    base.warmup_steps = 2000;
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
    control::box2d_warm_up();  // Box2D's lazy global init, before the worker threads
    std::atomic<std::size_t> next{0};
    std::mutex io;
    const auto t0 = std::chrono::steady_clock::now();
    auto worker = [&] {
      for (std::size_t i; (i = next.fetch_add(1)) < queue.size();) {
        Job& j = queue[i];
        RunArgs a{task, j.variant, j.seed, steps, eval_every, eval_episodes, final_episodes, base,
                  (dir / "runs" / (j.variant + "_seed" + std::to_string(j.seed) + ".csv")).string()};
        try {
          j.result = dispatch(a);
        } catch (const std::exception& e) {
          j.error = e.what();
        }
        std::lock_guard<std::mutex> lock(io);
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (j.error.empty())
          std::fprintf(stderr, "[validate %s] %zu/%zu %s seed %llu: final eval %.1f, %lld env steps, %.0f s (elapsed %.0f s)\n",
                       task.c_str(), i + 1, queue.size(), j.variant.c_str(), static_cast<unsigned long long>(j.seed),
                       j.result.final_return, static_cast<long long>(j.result.env_steps), j.result.wall_s, el);
        else
          std::fprintf(stderr, "[validate %s] %s seed %llu failed: %s\n", task.c_str(), j.variant.c_str(),
                       static_cast<unsigned long long>(j.seed), j.error.c_str());
      }
    };
    std::vector<std::thread> pool;
    for (int k = 0; k < std::min<int>(jobs, static_cast<int>(queue.size())); ++k) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
    for (const auto& j : queue)
      if (!j.error.empty()) throw hympo::Error("hympo_validate: " + j.variant + " seed " + std::to_string(j.seed) + ": " + j.error);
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
    for (const auto& v : variants) groups[group_of(v)].push_back(v);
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
      char row[512];
      std::snprintf(row, sizeof row, "| %s | %s | %.1f | %.1f | %.1f | %.1f | %.2f | %.0f | %s |\n", v.c_str(),
                    space.c_str(), f.mean, f.lo, f.hi, best, sm.mean, u.mean, stats.c_str());
      md << row;
      results[v] = {{"final_mean", f.mean}, {"final_min", f.lo}, {"final_max", f.hi}, {"best_periodic", best},
                    {"learner_step_ms", sm.mean}, {"updates_per_s", u.mean}, {"space", space}};
    }
    md << "\nPlots: ";
    for (const auto& p : plots) md << fs::path(p).filename().string() << " ";
    md << "\n";
    std::fprintf(stderr, "[validate %s] wrote %s (results.md, curves.csv, %zu plots)\n", task.c_str(), dir.string().c_str(),
                 plots.size());
    nlohmann::json j{{"example", "validate"},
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
