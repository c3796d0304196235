// SPDX-License-Identifier: Apache-2.0
#include "report.hpp"

#include <hympo/core/serialize.hpp>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <hympo/json/config.hpp>

extern char** environ;

namespace hympo_examples {

namespace fs = std::filesystem;

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::trunc);
  if (!f) throw hympo::IoError("cannot write " + path.string() + ": " + std::strerror(errno));
  f << text;
  f.flush();
  if (!f) throw hympo::IoError("writing " + path.string() + " failed (disk full?)");
  f.close();
  if (f.fail()) throw hympo::IoError("closing " + path.string() + " failed (disk full?)");
}

int run_program(const std::vector<std::string>& argv, const std::string& stdin_text) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  int in[2];
  if (::pipe(in) != 0) return 127;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, in[0], 0);
  posix_spawn_file_actions_addclose(&fa, in[1]);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(in[0]);
  if (rc != 0) {
    ::close(in[1]);
    return 127;
  }
  std::size_t done = 0;
  while (done < stdin_text.size()) {
    const ssize_t n = ::write(in[1], stdin_text.data() + done, stdin_text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  ::close(in[1]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

JsonFields& JsonFields::add(const std::string& key, const std::string& value) {
  f_.emplace_back(key, nlohmann::json(value).dump());
  return *this;
}
JsonFields& JsonFields::add(const std::string& key, double value) {
  f_.emplace_back(key, nlohmann::json(value).dump());
  return *this;
}
JsonFields& JsonFields::add(const std::string& key, std::int64_t value) {
  f_.emplace_back(key, nlohmann::json(value).dump());
  return *this;
}
std::string JsonFields::line() const {
  std::string out = "{";
  for (const auto& [k, v] : f_) out += (out.size() > 1 ? "," : "") + nlohmann::json(k).dump() + ":" + v;
  return out + "}";
}
JsonFields& JsonFields::add(const std::string& key, bool value) {
  f_.emplace_back(key, value ? "true" : "false");
  return *this;
}

void write_config(const fs::path& dir, const hympo::AgentConfig& cfg, const hympo::TrainOptions& opts) {
  write_file(dir / "config.json", hympo::config_to_json(cfg, opts).dump(2) + "\n");
}

int report_single_run(const std::string& name, const RunResult& r, const RunArgs& args, const Options& o,
                      const JsonFields& extra) {
  if (r.resumed_at >= 0)
    std::fprintf(stderr, "[%s] resumed from %s at %lld env steps\n", name.c_str(), args.resume_path.c_str(),
                 static_cast<long long>(r.resumed_at));
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : extra.fields()) j[k] = nlohmann::json::parse(v);
  j["example"] = name;
  j["seed"] = args.seed;
  j["eval_return"] = r.final_return;
  j["eval_episodes"] = args.final_eval_episodes;
  j["env_steps"] = r.env_steps;
  if (r.resumed_at >= 0) j["resumed_at"] = r.resumed_at;
  j["learner_steps"] = r.learner_steps;
  j["episodes"] = r.episodes;
  j["wall_s"] = r.wall_s;
  j["updates_per_s"] = r.wall_s > 0 ? static_cast<double>(r.train.learner_steps) / r.wall_s : 0.0;
  j["learner_threads"] = r.learner_threads;
  j["rate_limited"] = r.train.rate_limited;  // > 0: replay.max_transition_use set the pace at times
  j["train_return"] = std::isnan(r.train.train_return) ? nlohmann::json() : nlohmann::json(r.train.train_return);
  for (const auto& [key, value] : r.metrics) j[key] = value;  // a task's own figures (protocol_return)
  // A meta-action wrapper's figures (repeat rate, actuator or mode use, ...) for the last
  // evaluation episode.
  nlohmann::json stats = nlohmann::json::object();
  for (const auto& [key, value] : r.last_episode) stats[key] = value;
  if (!stats.empty()) j["last_eval_episode"] = stats;
  if (!std::isnan(args.threshold)) {
    j["threshold"] = args.threshold;
    j["first_env_steps_to_threshold"] =
        r.first_at_threshold ? nlohmann::json(r.first_at_threshold->env_steps) : nlohmann::json();
    j["first_wall_s_to_threshold"] =
        r.first_at_threshold ? nlohmann::json(r.first_at_threshold->wall_s) : nlohmann::json();
  }
  if (!o.out.empty()) write_file(fs::path(o.out) / "result.json", j.dump(2) + "\n");
  std::cout << j.dump() << std::endl;
  if (!std::cout) throw hympo::IoError("writing the result to stdout failed");
  return 0;
}

namespace {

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

// gnuplot strings are single-quoted; a quote inside is doubled.
std::string gp_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// One line per variant (mean over seeds) with a min/max band; the script goes to gnuplot's
// standard input (no shell: any --out path is just data). False when gnuplot is missing or fails.
bool plot(const fs::path& dir, const std::string& task, const std::string& group,
          const std::vector<std::string>& variants) {
  std::ostringstream f;
  f << "set terminal pngcairo size 900,560\nset output " << gp_quote((dir / (group + ".png")).string()) << "\n";
  f << "set title " << gp_quote(task + ": " + group + " (mean over seeds, band = min/max)") << "\n";
  f << "set xlabel 'environment steps'\nset ylabel 'evaluation return'\nset key bottom right\nset datafile separator "
       "','\n";
  f << "plot ";
  for (std::size_t i = 0; i < variants.size(); ++i) {
    const std::string data = gp_quote((dir / ("band_" + variants[i] + ".csv")).string());
    if (i) f << ", \\\n     ";
    f << data << " using 1:3:4 with filledcurves fs transparent solid 0.2 noborder lc " << i + 1 << " notitle, " << data
      << " using 1:2 with lines lw 2 lc " << i + 1 << " title " << gp_quote(variants[i]);
  }
  f << "\n";
  write_file(dir / (group + ".gp"), f.str());
  if (run_program({"gnuplot"}, f.str()) != 0) return false;
  // gnuplot exits 0 even when it could not write the whole file (a full disk): a PNG is
  // complete when it ends with its IEND chunk (type and CRC-32: 49 45 4E 44 AE 42 60 82).
  const fs::path png = dir / (group + ".png");
  std::ifstream in(png, std::ios::binary | std::ios::ate);
  static constexpr unsigned char iend[8] = {0x49, 0x45, 0x4E, 0x44, 0xAE, 0x42, 0x60, 0x82};
  unsigned char tail[8] = {};
  const bool whole = in && in.tellg() >= 16 && in.seekg(-8, std::ios::end) &&
                     in.read(reinterpret_cast<char*>(tail), 8) && std::memcmp(tail, iend, 8) == 0;
  if (!whole) throw hympo::IoError("writing the plot " + png.string() + " failed (disk full?)");
  return true;
}

}  // namespace

nlohmann::json write_sweep_report(const fs::path& dir, const SweepReport& rep, const std::vector<SweepRun>& runs,
                                  const std::vector<std::string>& group_of) {
  // Curves: all runs in one CSV, and per variant the mean / min / max over seeds at each
  // evaluation point (the seeds of a variant evaluate at the same env steps).
  std::ostringstream curves;
  curves << "variant,seed,env_steps,mean_return\n";
  for (const auto& j : runs)
    for (const auto& e : j.result.curve)
      curves << j.variant << "," << j.seed << "," << e.env_steps << "," << e.mean_return << "\n";
  write_file(dir / "curves.csv", curves.str());
  for (const auto& v : rep.variants) {
    std::ostringstream band;
    std::map<std::int64_t, std::vector<double>> at;
    for (const auto& j : runs)
      if (j.variant == v && j.error.empty())
        for (const auto& e : j.result.curve) at[e.env_steps].push_back(e.mean_return);
    for (const auto& [x, ys] : at) {
      const Summary s = summarise(ys);
      band << x << "," << s.mean << "," << s.lo << "," << s.hi << "\n";
    }
    write_file(dir / ("band_" + v + ".csv"), band.str());
  }
  std::map<std::string, std::vector<std::string>> groups;
  for (std::size_t i = 0; i < rep.variants.size(); ++i) groups[group_of[i]].push_back(rep.variants[i]);
  std::vector<std::string> plots;
  for (const auto& [g, vs] : groups)
    if (plot(dir, rep.task, g, vs)) plots.push_back((dir / (g + ".png")).string());

  // Table and JSON.
  nlohmann::json results = nlohmann::json::object();
  std::ostringstream md;
  md << "# " << rep.task << "\n\n" << rep.steps << " env steps per run, seeds";
  for (auto s : rep.seeds) md << " " << s;
  md << "; final evaluation " << rep.final_episodes << " episodes (policy mode); AgentConfig::small() with "
     << rep.warmup_steps << " warm-up steps.\n\n";
  md << "| variant | space | final return mean | min | max | best periodic eval (mean over seeds) | learner step (ms) "
        "| updates/s | last eval episode |\n";
  md << "|---|---|---|---|---|---|---|---|---|\n";
  std::int64_t env_total = 0, learner_total = 0;
  for (const auto& v : rep.variants) {
    std::vector<double> finals, step_ms, ups, train_returns;
    std::int64_t episodes = 0;
    std::map<std::int64_t, std::vector<double>> at;
    std::string space, stats;
    for (const auto& j : runs) {
      if (j.variant != v || !j.error.empty()) continue;
      finals.push_back(j.result.final_return);
      train_returns.push_back(j.result.train.train_return);
      episodes += j.result.episodes;
      step_ms.push_back(1e3 * j.result.learner_step_s);
      ups.push_back(j.result.wall_s > 0 ? static_cast<double>(j.result.train.learner_steps) / j.result.wall_s : 0.0);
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
    if (finals.empty()) {
      md << "| " << v << " | - | failed | | | | | | |\n";
      results[v] = {{"failed", true}};
      continue;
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
    results[v] = {{"final_mean", f.mean},
                  {"final_min", f.lo},
                  {"final_max", f.hi},
                  {"best_periodic", at.empty() ? nlohmann::json() : nlohmann::json(best)},
                  {"learner_step_ms", sm.mean},
                  {"updates_per_s", u.mean},
                  {"train_return", summarise(train_returns).mean},
                  {"episodes", episodes},
                  {"space", space}};
  }
  // A task's own evaluation figures (e.g. peg-in-hole successes), one row per run.
  std::vector<std::string> metric_keys;
  for (const auto& j : runs)
    for (const auto& [k, x] : j.result.metrics)
      if (std::find(metric_keys.begin(), metric_keys.end(), k) == metric_keys.end()) metric_keys.push_back(k);
  if (!metric_keys.empty()) {
    md << "\n| variant | seed |";
    for (const auto& k : metric_keys) md << " " << k << " |";
    md << "\n|---|---|";
    for (std::size_t i = 0; i < metric_keys.size(); ++i) md << "---|";
    md << "\n";
    for (const auto& j : runs) {
      if (!j.error.empty()) continue;
      md << "| " << j.variant << " | " << j.seed << " |";
      for (const auto& k : metric_keys) {
        const auto it = j.result.metrics.find(k);
        char buf[32] = "-";
        if (it != j.result.metrics.end()) std::snprintf(buf, sizeof buf, "%.4g", it->second);
        md << " " << buf << " |";
      }
      md << "\n";
    }
    for (const auto& v : rep.variants) {
      nlohmann::json m = nlohmann::json::object();
      for (const auto& k : metric_keys) {
        std::vector<double> xs;
        for (const auto& j : runs)
          if (j.variant == v && j.result.metrics.count(k)) xs.push_back(j.result.metrics.at(k));
        if (!xs.empty()) m[k] = summarise(xs).mean;
      }
      results[v]["metrics"] = m;
    }
  }
  nlohmann::json failed = nlohmann::json::array();
  for (const auto& j : runs)
    if (!j.error.empty()) {
      md << "\nFailed: " << j.variant << " seed " << j.seed << ": " << j.error << "\n";
      failed.push_back({{"variant", j.variant}, {"seed", j.seed}, {"error", j.error}});
    }
  md << "\nPlots: ";
  for (const auto& p : plots) md << fs::path(p).filename().string() << " ";
  md << "\n";
  write_file(dir / "results.md", md.str());
  std::fprintf(stderr, "[%s %s] wrote %s (results.md, curves.csv, %zu plots)\n", rep.program.c_str(), rep.task.c_str(),
               dir.string().c_str(), plots.size());
  const auto& first = results[rep.variants.front()];
  nlohmann::json j{{"example", rep.program},
                   {"task", rep.task},
                   {"eval_return", first.contains("final_mean") ? first["final_mean"] : nlohmann::json()},
                   {"eval_variant", rep.variants.front()},
                   {"env_steps", env_total},
                   {"learner_steps", learner_total},
                   {"wall_s", rep.wall_s},
                   {"results", results}};
  if (!failed.empty()) j["failed"] = failed;
  write_file(dir / "result.json", j.dump(2) + "\n");
  return j;
}

}  // namespace hympo_examples
