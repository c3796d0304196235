// SPDX-License-Identifier: Apache-2.0
// hympo_goal_search: what the benchmark Goal (kick-to aims at (x, x)) allows, measured by the
// search policy of tasks/pamdp/goal_search.hpp on fresh episodes. It sees the simulator's state
// and simulates its choices, so it is a yardstick for the learned agents' P(goal), not an agent.
// With --policy FILE it plays a hybrid Goal policy's mode on the same episodes instead, and
// reports where it scores: by the start's side and distance from the centre line, and how often
// it opens with a kick-to or shoots left (docs/results-pamdp.md, "What the agent found").
//   hympo_goal_search --depth 2 --episodes 100 --seed 4242
//   hympo_goal_search --policy docs/results/policies/goal_hybrid_seed1.policy --episodes 100 --seed 15939
// prints a progress line per 10 episodes on stderr and one JSON line on stdout.
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <hympo/hympo.hpp>
#include <nlohmann/json.hpp>
#include <tasks/pamdp/goal.hpp>
#include <tasks/pamdp/goal_search.hpp>

#include "common/cli_checks.hpp"

namespace {
/// The start bands of the report (the start's y, the player on the half-way line).
const char* band(double y) { return y < -10 ? "below -10" : y < 0 ? "-10 to 0" : y < 10 ? "0 to 10" : "above 10"; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The search policy's P(goal) on the benchmark Goal (a yardstick, not an agent)"};
  goal::Search search;
  int episodes = 100;
  std::uint64_t seed = 4242;
  app.add_option("--depth", search.depth, "kick-tos the search may plan before its shot")->check(CLI::Range(0, 3));
  app.add_option("--episodes", episodes, "episodes from fresh starts")->check(CLI::Range(1, 1000000));
  app.add_option("--seed", seed, "the episodes' random stream")->check(hympo_examples::seed_check());
  app.add_option("--kick-samples", search.kick_samples, "simulations per kick-to")->check(CLI::Range(1, 100));
  app.add_option("--shot-samples", search.shot_samples, "simulations per shot")->check(CLI::Range(1, 100));
  std::string policy;
  app.add_option("--policy", policy, "play this hybrid Goal policy's mode instead of the search")
      ->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);

  const auto t0 = std::chrono::steady_clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  hympo::Rng rng(seed);
  int goals = 0;
  nlohmann::json bands = nlohmann::json::object();
  int kick_first = 0, shoot_left = 0;
  std::optional<hympo::PolicyRunner<goal::Goal::action_space>> runner;
  if (!policy.empty()) runner = hympo::PolicyRunner<goal::Goal::action_space>::load(policy);
  for (int ep = 1; ep <= episodes; ++ep) {
    if (runner) {  // the policy's mode on the episode the search would play (the same starts)
      goal::Goal env;
      hympo::TimeStep ts = env.reset(rng);
      const char* b = band(env.sim().player.pos.y);
      bool first = true, left = false;
      while (!ts.last()) {
        const auto& a = runner->act(ts.observation);
        kick_first += first && a.discrete[0] == goal::kick_to ? 1 : 0;
        left = left || a.discrete[0] == goal::shoot_left;
        first = false;
        ts = env.step(a);
      }
      shoot_left += left ? 1 : 0;
      goals += env.scored() ? 1 : 0;
      if (!bands.contains(b)) bands[b] = {{"episodes", 0}, {"scored", 0}};
      bands[b]["episodes"] = bands[b]["episodes"].get<int>() + 1;
      bands[b]["scored"] = bands[b]["scored"].get<int>() + (env.scored() ? 1 : 0);
    } else {
      goal::Sim sim;
      sim.rng = rng.split();
      sim.reset();
      goals += search.play(sim) ? 1 : 0;
    }
    if (ep % 10 == 0 || ep == episodes)
      std::fprintf(stderr, "hympo_goal_search: %d / %d episodes, P(goal) so far %.3f, %.1f s\n", ep, episodes,
                   goals / static_cast<double>(ep), seconds());
  }
  nlohmann::json j = {{"goal_probability", goals / static_cast<double>(episodes)},
                      {"episodes", episodes},
                      {"seed", seed},
                      {"wall_s", seconds()}};
  if (runner) {
    j["policy"] = policy;
    j["by_start"] = bands;
    j["kick_first_episodes"] = kick_first;
    j["shoot_left_episodes"] = shoot_left;
  } else {
    j["depth"] = search.depth;
  }
  std::printf("%s\n", j.dump().c_str());
  return 0;
}
