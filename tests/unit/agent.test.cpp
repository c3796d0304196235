// SPDX-License-Identifier: Apache-2.0
// The Agent entry point: a learning smoke test on a small hybrid task, determinism of the
// single-thread loop, callbacks that stop training, bad environments, the threaded mode and
// config validation.
#include <catch2/catch.hpp>

#include <hympo/agent/agent.hpp>

#include <functional>
#include <string>
#include <vector>

#include "toy_envs.hpp"

using namespace hympo;

namespace {
AgentConfig tiny() {
  AgentConfig c = AgentConfig::small();
  c.policy.hidden = {32, 32};
  c.critic.hidden = {32, 32};
  c.batch_size = 32;
  c.warmup_steps = 200;
  c.mpo.target_update_period = 50;
  c.progress_seconds = 0;
  return c;
}
struct Recorder {
  std::vector<UpdateStats> stats;
  void on_update(const UpdateStats& s) { stats.push_back(s); }
};
}  // namespace

TEST_CASE("Smoke: the agent learns the hybrid point mass", "[agent][learning]") {
  toy::PointMass env;
  Agent<toy::PointMass> agent(env.spec(), tiny(), 7);
  const double before = agent.evaluate(env, 20);
  const TrainResult r = agent.train(env, 4000);
  const double after = agent.evaluate(env, 20);
  INFO("before " << before << " after " << after);
  CHECK(r.env_steps == 4000);
  CHECK(r.learner_steps == 4000 - 200 + 1);
  CHECK(r.episodes == 100);
  // Doing nothing scores about -20 (mean |x0| = 0.5 over 40 steps); a controller that brings
  // the mass to 0 scores about -5. The untrained policy's mode (mean 0) does nothing.
  CHECK(before < -12);
  CHECK(after > -9);
}

TEST_CASE("Same seed, same binary: bit-identical learner statistics", "[agent][determinism]") {
  toy::PointMass e1, e2;
  Agent<toy::PointMass> a1(e1.spec(), tiny(), 3), a2(e2.spec(), tiny(), 3);
  Recorder r1, r2;
  a1.train(e1, 600, r1);
  a2.train(e2, 600, r2);
  REQUIRE(r1.stats.size() == 401);
  CHECK(r1.stats == r2.stats);
  CHECK(a1.learner().policy().params().value == a2.learner().policy().params().value);
}

TEST_CASE("Evaluation uses its own random stream and does not change training", "[agent][determinism]") {
  toy::PointMass e1, e2, eval_env;
  Agent<toy::PointMass> a1(e1.spec(), tiny(), 5), a2(e2.spec(), tiny(), 5);
  a1.train(e1, 300);
  a2.train(e2, 300);
  a2.evaluate(eval_env, 3);
  Recorder r1, r2;
  a1.train(e1, 300, r1);
  a2.train(e2, 300, r2);
  CHECK(r1.stats == r2.stats);
}

TEST_CASE("A callback returning true stops training - hooks are optional", "[agent][callbacks]") {
  toy::PointMass env;
  Agent<toy::PointMass> agent(env.spec(), tiny(), 1);
  struct StopAfter {
    int n = 0;
    bool on_update(const UpdateStats&) { return ++n >= 10; }
  } stop;
  struct Episodes {
    int n = 0;
    void on_episode(const EpisodeInfo& e) {
      ++n;
      CHECK(e.length == 40);
    }
  } episodes;
  struct Nothing {} nothing;
  const TrainResult r = agent.train(env, 100000, stop, episodes, nothing);
  CHECK(r.stopped_by_callback);
  CHECK(r.learner_steps == 10);
  CHECK(r.env_steps == 200 + 9);
  CHECK(episodes.n == 5);
}

TEST_CASE("A NaN observation stops training with an error naming the environment and step", "[agent][env]") {
  toy::Faulty env;
  Agent<toy::Faulty> agent(env.spec(), tiny(), 1);
  CHECK_THROWS_WITH(agent.train(env, 100), Catch::Contains("faulty-env at step 3") && Catch::Contains("nan"));
  CHECK(agent.replay().transitions_added() == 2);  // the bad step never reached replay
  toy::Faulty wrong{2, true};
  Agent<toy::Faulty> agent2(wrong.spec(), tiny(), 1);
  CHECK_THROWS_AS(agent2.train(wrong, 100), EnvironmentError);
}

TEST_CASE("Threaded mode: an actor thread and the learner run together and finish", "[agent][threads]") {
  toy::PointMass env, eval_env;
  AgentConfig c = tiny();
  c.threaded = true;
  c.eval_every = 500;
  c.eval_episodes = 2;
  Agent<toy::PointMass> agent(env.spec(), c, 2);
  const TrainResult r = agent.train(env, eval_env, 1500);
  CHECK(r.env_steps == 1500);
  CHECK(r.learner_steps >= 1);
  CHECK(r.learner_steps <= 1500 - 200 + 1);  // never ahead of updates_per_step x env steps
  CHECK(r.evals.size() >= 1);
  CHECK(std::isfinite(r.last_stats.critic_loss));
}

TEST_CASE("act() returns the clipped policy mode", "[agent]") {
  toy::PointMass env;
  Agent<toy::PointMass> agent(env.spec(), tiny(), 1);
  VectorX obs(2);
  obs << 0.5f, 0.0f;
  const auto a = agent.act(obs);
  CHECK(a.continuous(0) >= -1.0f);
  CHECK(a.continuous(0) <= 1.0f);
  CHECK((a.discrete[0] == 0 || a.discrete[0] == 1));
  CHECK_THROWS_AS(agent.act(VectorX::Zero(3)), DimensionError);
}

TEST_CASE("AgentConfig::validate names every invalid field", "[agent][config]") {
  using F = std::function<void(AgentConfig&)>;
  const std::vector<std::pair<std::string, F>> cases = {
      {"AgentConfig.mpo.epsilon", [](AgentConfig& c) { c.mpo.epsilon = 0; }},
      {"AgentConfig.policy.hidden", [](AgentConfig& c) { c.policy.hidden.clear(); }},
      {"AgentConfig.critic.hidden[]", [](AgentConfig& c) { c.critic.hidden = {0}; }},
      {"AgentConfig.policy.init_std", [](AgentConfig& c) { c.policy.init_std = 0; }},
      {"AgentConfig.replay.sequence_length", [](AgentConfig& c) { c.replay.sequence_length = 0; }},
      {"AgentConfig.replay.capacity", [](AgentConfig& c) { c.replay.capacity = 2; }},
      {"AgentConfig.replay.max_transition_use", [](AgentConfig& c) { c.replay.max_transition_use = -1; }},
      {"AgentConfig.batch_size", [](AgentConfig& c) { c.batch_size = 0; }},
      {"AgentConfig.warmup_steps", [](AgentConfig& c) { c.warmup_steps = -1; }},
      {"AgentConfig.updates_per_step", [](AgentConfig& c) { c.updates_per_step = 0; }},
      {"AgentConfig.actor_update_period", [](AgentConfig& c) { c.actor_update_period = 0; }},
      {"AgentConfig.eval_every", [](AgentConfig& c) { c.eval_every = -5; }},
      {"AgentConfig.eval_episodes", [](AgentConfig& c) { c.eval_episodes = 0; }},
      {"AgentConfig.progress_seconds", [](AgentConfig& c) { c.progress_seconds = -1; }},
  };
  CHECK_NOTHROW(AgentConfig{}.validate());
  CHECK_NOTHROW(AgentConfig::small().validate());
  for (const auto& [field, mutate] : cases) {
    AgentConfig c;
    mutate(c);
    INFO(field);
    CHECK_THROWS_WITH(c.validate(), Catch::Contains(field));
    toy::PointMass env;
    CHECK_THROWS_AS(Agent<toy::PointMass>(env.spec(), c, 1), ConfigError);
  }
}
