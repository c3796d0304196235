// SPDX-License-Identifier: Apache-2.0
#include "sweep.hpp"

#include <CLI/CLI.hpp>
#include <hympo/core/error.hpp>
#include "cli_checks.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include <hympo/json/config.hpp>
#include "cli.hpp"
#include "cli_detail.hpp"
#include "report.hpp"

namespace hympo_examples {

namespace fs = std::filesystem;

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string robot_task(const SweepSpec& spec, const std::string& task, const std::string& robot) {
  if (spec.robots.empty()) return task;
  for (const auto& r : spec.robots)
    if (!r.task_suffix.empty() && task.ends_with(r.task_suffix)) {
      if (!robot.empty() && robot != r.name)
        throw hympo::ConfigError("--task " + task + " is the task on the " + r.name + "; --robot " + robot +
                                 " contradicts it (give the task without \"" + r.task_suffix + "\")");
      return task;
    }
  const std::string& name = robot.empty() ? spec.robots.front().name : robot;
  for (const auto& r : spec.robots)
    if (r.name == name) return task + r.task_suffix;
  throw hympo::ConfigError("--robot " + robot + " is not a robot of " + spec.program);
}

int run_sweep(int argc, char** argv, const SweepSpec& spec) {
  return guarded_main([&]() -> int {
    CLI::App app{spec.program + ": " + spec.description};
    Options o;
    o.steps = spec.default_steps;
    o.eval_every = spec.default_eval_every;
    o.eval_episodes = 20;
    o.periodic_eval_episodes = 5;
    std::string task = spec.tasks.front(), experiments = spec.default_experiments, seeds_arg = "1,2,3";
    std::string out = spec.default_out;
    std::uint64_t seed = 0;
    int jobs = 2;
    std::string task_list;
    for (const auto& t : spec.tasks) task_list += (task_list.empty() ? "" : ", ") + t;
    add_shared_flags(app, o, /*single_run=*/false);
    app.add_option("--task", task, task_list)->check(CLI::IsMember(spec.tasks))->capture_default_str();
    std::string robot;
    if (!spec.robots.empty()) {
      std::vector<std::string> names;
      std::string help = "the robot behind the task:";
      for (const auto& r : spec.robots) {
        names.push_back(r.name);
        help += " " + r.name + " (" + r.help + ")" + (names.size() == 1 ? ", the default;" : ";");
      }
      help.pop_back();
      app.add_option("--robot", robot, help)->check(CLI::IsMember(names));
    }
    app.add_option("--experiments", experiments, "comma list of groups (" + spec.groups_help + ") and variants")
        ->capture_default_str();
    app.add_option("--seeds", seeds_arg, "comma list of seeds")->capture_default_str();
    app.add_option("--seed", seed, "a single seed (overrides --seeds)")->check(seed_check());
    app.add_option("--jobs", jobs, "runs trained at the same time (one thread each)")
        ->capture_default_str()
        ->check(CLI::Range(1, 256));
    app.add_option("--out", out, "output directory")->capture_default_str();
    app.add_option("--checkpoint-every", o.checkpoint_every,
                   "write <out>/<task>/runs/<variant>_seed<k>.hympo at the first episode end after every N env steps")
        ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 50));
    app.add_option("--resume", o.resume,
                   "continue up to --steps: a checkpoint file (one run only), or an --out directory of an earlier "
                   "sweep (each run from its own checkpoint there, when it has one)")
        ->check(CLI::ExistingPath);
    std::string evaluate;
    int protocol_episodes = 100;
    if (spec.has_protocol)
      app.add_option("--protocol-episodes,--episodes", protocol_episodes,
                     "episodes of the task's evaluation protocol after training and in --evaluate")
          ->capture_default_str()
          ->check(CLI::Range(1, 100000));
    std::string record;
    if (spec.can_record)
      app.add_option("--record", record,
                     "write the evaluation protocol's first 10 episodes to this file as a recording (the scene, "
                     "the bodies' poses, the actions and choices, the task's signals) for the viewer: with "
                     "--evaluate its evaluation's, else each run's final one (several runs: the file's name gets "
                     "_<variant>_seed<k> before its extension); the figures printed do not change");
    if (spec.evaluate)
      app.add_option("--evaluate", evaluate,
                     "run the evaluation protocol from this policy file (<variant>_seed<k>.policy, as every run "
                     "exports" +
                         std::string(spec.task_in_policy_name ? ", or <task>_<variant>_seed<k>.policy" : "") +
                         "; --experiments V and --seed K override the name) and exit: no training")
          ->check(CLI::ExistingFile);
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e);
    }
    if (o.quick && app.count("--task") == 0 && !spec.quick_task.empty()) task = spec.quick_task;
    task = robot_task(spec, task, robot);
    if (!evaluate.empty()) {
      // The variant and seed from the file's name unless given.
      std::string stem = fs::path(evaluate).stem().string();
      if (spec.task_in_policy_name) {
        // The longest task that names the file's prefix (e.g. "goal-kick-xy" before "goal").
        std::string named;
        for (const auto& t : spec.tasks)
          if (stem.rfind(t + "_", 0) == 0 && t.size() > named.size()) named = t;
        if (!named.empty()) {
          if (app.count("--task") && named != task)
            throw hympo::ConfigError("--evaluate " + evaluate + ": the file is named for task \"" + named +
                                     "\", not --task " + task);
          task = named;
          stem = stem.substr(named.size() + 1);
        }
      }
      const auto at = stem.rfind("_seed");
      std::string variant = app.count("--experiments") ? experiments : stem.substr(0, at);
      std::uint64_t s = 0;
      if (app.count("--seed"))
        s = seed;
      else if (at != std::string::npos)
        s = hympo_examples::parse_seed(stem.substr(at + 5), "--evaluate " + evaluate + " (the seed in its name)");
      else
        throw hympo::ConfigError("--evaluate " + evaluate + ": give --seed (the name is not <variant>_seed<k>.policy)");
      const auto known = spec.variants_of ? spec.variants_of(task) : std::vector<std::string>{variant};
      if (!app.count("--experiments") && std::find(known.begin(), known.end(), variant) == known.end()) {
        // A run's label after the variant (platform_hybrid_200k_seed1, goal_hybrid_minstd010_seed1):
        // the longest variant that starts the name and is followed by "_".
        std::string longest;
        for (const auto& v : known)
          if (variant.rfind(v + "_", 0) == 0 && v.size() > longest.size()) longest = v;
        if (!longest.empty()) variant = longest;
      }
      if (at == std::string::npos && !app.count("--experiments"))
        throw hympo::ConfigError("--evaluate " + evaluate + ": give --experiments VARIANT");
      if (std::find(known.begin(), known.end(), variant) == known.end())
        throw hympo::ConfigError("--evaluate: variant \"" + variant + "\" is not one of " + task + "'s");
      if (spec.before_threads) spec.before_threads();
      const auto t0 = std::chrono::steady_clock::now();
      std::map<std::string, double> m;
      try {
        m = spec.evaluate(evaluate, task, variant, s, protocol_episodes, record);
      } catch (const hympo::DimensionError& e) {
        if (spec.robots.empty()) throw;
        std::string names;
        for (const auto& r : spec.robots) names += (names.empty() ? "" : ", ") + r.name;
        throw hympo::DimensionError(std::string(e.what()) + " (" + evaluate + " does not fit task " + task +
                                    ": was it trained on another robot? --robot " + names + ")");
      }
      nlohmann::json j;
      j["program"] = spec.program;
      j["task"] = task;
      j["variant"] = variant;
      j["seed"] = s;
      j["policy"] = evaluate;
      if (!record.empty()) j["recording"] = record;
      for (const auto& [k, v] : m) j[k] = v;
      j["env_steps"] = 0;
      j["learner_steps"] = 0;
      j["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::cout << j.dump() << std::endl;
      return 0;
    }
    if (o.quick) {
      if (app.count("--steps") == 0) o.steps = spec.quick_steps;
      if (app.count("--experiments") == 0 && !spec.quick_experiments.empty()) experiments = spec.quick_experiments;
      if (app.count("--seeds") == 0 && app.count("--seed") == 0) seeds_arg = "1";
      if (app.count("--eval-every") == 0) o.eval_every = spec.quick_eval_every;
      if (app.count("--eval-episodes") == 0) o.eval_episodes = 5;
    }
    // Everything is checked before the first run starts.
    std::vector<std::uint64_t> seeds;
    if (app.count("--seed"))
      seeds.push_back(seed);
    else
      for (const auto& s : split_list(seeds_arg)) seeds.push_back(hympo_examples::parse_seed(s, "--seeds"));
    // Groups may overlap ("comparison,hybrid"): each variant runs once, in its first place.
    std::vector<std::string> variants;
    for (const auto& v : spec.expand(task, split_list(experiments)))
      if (std::find(variants.begin(), variants.end(), v) == variants.end()) variants.push_back(v);
    if (variants.empty() || seeds.empty()) throw hympo::ConfigError(spec.program + ": no variants or no seeds");
    // A run's files are named by its variant and seed: one given twice would run twice into them.
    for (std::size_t i = 0; i < seeds.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (seeds[i] == seeds[j])
          throw hympo::ConfigError("--seeds: seed " + std::to_string(seeds[i]) +
                                   " is given twice (each run writes files named by its seed)");

    if (spec.variants_of) {
      const auto known = spec.variants_of(task);
      for (const auto& v : variants)
        if (std::find(known.begin(), known.end(), v) == known.end()) {
          std::string list;
          for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
          throw hympo::ConfigError(spec.program + ": variant \"" + v + "\" does not apply to " + task +
                                   " (it has: " + list + ")");
        }
    }
    RunArgs base;
    base.config = spec.base;
    base.options.progress_seconds = 0;  // one line per finished run instead (runs share stderr)
    if (!o.config.empty()) hympo::load_config(o.config, base.config, base.options);
    base.task = task;
    base.steps = o.steps;
    base.final_eval_episodes = o.eval_episodes;
    base.options.eval_every = o.eval_every;
    base.options.eval_episodes = o.periodic_eval_episodes;
    if (o.threaded) base.options.threaded = true;
    // Runs trained side by side share the cores: one learner thread each unless asked.
    if (o.learner_threads >= 0)
      base.options.learner_threads = o.learner_threads;
    else if (jobs > 1)
      base.options.learner_threads = 1;
    base.time_learner_step = true;
    base.protocol_episodes = protocol_episodes;
    base.config.validate();
    base.options.validate();

    std::vector<SweepRun> queue;
    for (const auto& v : variants)
      for (auto s : seeds) queue.push_back({v, s, {}, {}});
    if (!o.resume.empty() && !fs::is_directory(o.resume) && queue.size() != 1)
      throw hympo::ConfigError(spec.program + ": --resume FILE continues one run; this sweep has " +
                               std::to_string(queue.size()) +
                               " (give one variant and one seed, or an --out directory)");
    const fs::path dir = fs::path(out) / task;
    fs::create_directories(dir / "runs");
    write_file(dir / "config.json", hympo::config_to_json(base.config, base.options).dump(2) + "\n");
    auto run_file = [&](const fs::path& root, const SweepRun& j) {
      return (root / task / "runs" / (j.variant + "_seed" + std::to_string(j.seed) + ".hympo")).string();
    };
    if (!o.resume.empty() && fs::is_directory(o.resume)) {
      std::size_t found = 0;
      for (const auto& j : queue) found += fs::exists(run_file(o.resume, j)) ? 1 : 0;
      if (found == 0)
        std::fprintf(stderr, "[%s] --resume %s holds no checkpoint of these runs: every run starts anew\n",
                     spec.program.c_str(), o.resume.c_str());
    }
    if (spec.before_threads) spec.before_threads();  // e.g. Box2D's lazy global init
    std::atomic<std::size_t> next{0};
    std::mutex io;
    const auto t0 = std::chrono::steady_clock::now();
    auto worker = [&] {
      for (std::size_t i; (i = next.fetch_add(1)) < queue.size();) {
        SweepRun& j = queue[i];
        RunArgs a = base;
        a.variant = j.variant;
        a.seed = j.seed;
        a.options.csv_path = (dir / "runs" / (j.variant + "_seed" + std::to_string(j.seed) + ".csv")).string();
        a.policy_path = (dir / "runs" / (j.variant + "_seed" + std::to_string(j.seed) + ".policy")).string();
        if (!record.empty()) {
          const fs::path r(record);
          a.record_path = queue.size() == 1 ? record
                                            : (r.parent_path() / (r.stem().string() + "_" + j.variant + "_seed" +
                                                                  std::to_string(j.seed) + r.extension().string()))
                                                  .string();
        }
        if (o.checkpoint_every > 0) {
          a.options.checkpoint_every = o.checkpoint_every;
          a.options.checkpoint_path = run_file(out, j);
        }
        if (!o.resume.empty()) {
          if (!fs::is_directory(o.resume))
            a.resume_path = o.resume;
          else if (fs::exists(run_file(o.resume, j)))
            a.resume_path = run_file(o.resume, j);
        }
        try {
          j.result = spec.dispatch(a);
        } catch (const std::exception& e) {
          j.error = e.what();
        }
        std::lock_guard<std::mutex> lock(io);
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (j.error.empty())
          std::fprintf(stderr,
                       "[%s %s] %zu/%zu %s seed %llu: final eval %.1f, %lld env steps, %.0f s (elapsed %.0f s)\n",
                       spec.program.c_str(), task.c_str(), i + 1, queue.size(), j.variant.c_str(),
                       static_cast<unsigned long long>(j.seed), j.result.final_return,
                       static_cast<long long>(j.result.env_steps), j.result.wall_s, el);
        else
          std::fprintf(stderr, "[%s %s] %s seed %llu failed: %s\n", spec.program.c_str(), task.c_str(),
                       j.variant.c_str(), static_cast<unsigned long long>(j.seed), j.error.c_str());
      }
    };
    std::vector<std::thread> pool;
    for (int k = 0; k < std::min<int>(jobs, static_cast<int>(queue.size())); ++k) pool.emplace_back(worker);
    for (auto& t : pool) t.join();

    SweepReport rep;
    rep.program = spec.program;
    rep.task = task;
    rep.variants = variants;
    rep.seeds = seeds;
    rep.steps = o.steps;
    rep.final_episodes = o.eval_episodes;
    rep.warmup_steps = base.config.warmup_steps;
    rep.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::vector<std::string> groups;
    for (const auto& v : variants) groups.push_back(spec.group_of ? spec.group_of(v) : std::string("all"));
    const nlohmann::json j = write_sweep_report(dir, rep, queue, groups);
    std::cout << j.dump() << std::endl;
    std::size_t failed = 0;
    for (const auto& r : queue) failed += r.error.empty() ? 0 : 1;
    if (failed) {
      std::fprintf(stderr, "error: %s: %zu of %zu runs failed (the others' results are in %s)\n", spec.program.c_str(),
                   failed, queue.size(), dir.string().c_str());
      return 1;
    }
    return 0;
  });
}

}  // namespace hympo_examples
