// SPDX-License-Identifier: Apache-2.0
// Policy files and PolicyRunner: the runner acts exactly as the agent that exported it (mode),
// samples from the same distribution (categorical frequencies against the softmax, Gaussian
// moments against mean and sigma), and rejects bad files and bad observations clearly.
#include <catch2/catch.hpp>

#include <hympo/hympo.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "files.hpp"
#include "toy_envs.hpp"

using namespace hympo;
namespace fs = std::filesystem;

namespace {
using PMSpace = toy::PointMass::action_space;
AgentConfig policy_tiny() { return toy::tiny_config(); }
fs::path policy_dir() { return testfiles::temp_dir("policy"); }
using testfiles::slurp;
using testfiles::spit;
/// How many of `n` random observations in [-2, 2]^2 get another action from `runner` than
/// from `agent`.
template <class A, class R>
int actions_differ(A& agent, R& runner, Rng& rng, int n) {
  int differ = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2f obs(static_cast<float>(rng.uniform(-2.0, 2.0)), static_cast<float>(rng.uniform(-2.0, 2.0)));
    const Action<PMSpace> want = agent.act(obs);
    differ += !(runner.act(obs) == want);
  }
  return differ;
}
}  // namespace

TEST_CASE("A runner loaded from an exported policy acts exactly as the agent", "[policy]") {
  const fs::path file = policy_dir() / "pm.policy";
  toy::PointMass env;
  Agent<toy::PointMass> agent(env.spec(), policy_tiny(), 5);
  agent.train(env, 400);  // some learner updates, so the policy is not the initial one
  REQUIRE(agent.learner().steps() > 0);
  agent.export_policy(file.string());
  CHECK(fs::file_size(file) < 20000);  // two 16-unit layers: small
  auto runner = PolicyRunner<PMSpace>::load(file.string());
  CHECK(runner.observation_dims() == 2);
  CHECK(runner.spec().name == "point-mass");
  Rng rng(2);
  CHECK(actions_differ(agent, runner, rng, 200) == 0);
}

TEST_CASE("With observation normalisation, the runner applies the agent's statistics, frozen", "[policy][normalizer]") {
  const fs::path file = policy_dir() / "pm_norm.policy";
  toy::PointMass env;
  AgentConfig cfg = policy_tiny();
  cfg.normalize_observations = true;
  Agent<toy::PointMass> agent(env.spec(), cfg, 6);
  agent.train(env, 400);
  REQUIRE(agent.learner().steps() > 0);
  agent.export_policy(file.string());
  auto runner = PolicyRunner<PMSpace>::load(file.string());
  REQUIRE(runner.normalizer() != nullptr);
  CHECK(runner.normalizer()->count() == 400 + 400 / 40);  // every observation of the acting stream
  Rng rng(3);
  CHECK(actions_differ(agent, runner, rng, 200) == 0);
  // Evaluating does not move the statistics (frozen outside training).
  agent.evaluate(env, 2);
  agent.export_policy(file.string());
  CHECK(*PolicyRunner<PMSpace>::load(file.string()).normalizer() == *runner.normalizer());
  // Without the normalizer the same network acts differently: it is really applied.
  PolicyRunner<PMSpace> raw(agent.learner().policy(), env.spec());
  CHECK(actions_differ(agent, raw, rng, 50) > 0);
}

TEST_CASE("Observation normalisation in threaded mode: the statistics see every observation", "[policy][normalizer]") {
  toy::PointMass env;
  AgentConfig cfg = policy_tiny();
  cfg.normalize_observations = true;
  TrainOptions o = toy::quiet();
  o.threaded = true;
  Agent<toy::PointMass> agent(env.spec(), cfg, 8, o);
  agent.train(env, 400);
  const fs::path file = policy_dir() / "pm_thr.policy";
  agent.export_policy(file.string());
  auto runner = PolicyRunner<PMSpace>::load(file.string());
  REQUIRE(runner.normalizer() != nullptr);
  CHECK(runner.normalizer()->count() == 410);
  const Eigen::Vector2f obs(-0.4f, 0.7f);
  CHECK(runner.act(obs) == agent.act(obs));
}

TEST_CASE("A policy file of format 1 (no normalizer) still loads and acts", "[policy]") {
  toy::PointMass env;
  Agent<toy::PointMass> agent(env.spec(), policy_tiny(), 7);
  agent.train(env, 200);
  const std::string v1 =
      io::seal(io::Kind::policy, io::policy_payload(agent.learner().policy(), env.spec(), nullptr, 1), 1);
  auto runner = PolicyRunner<PMSpace>::from_bytes(v1, "v1");
  CHECK(runner.normalizer() == nullptr);
  const Eigen::Vector2f obs(0.5f, 0.1f);
  CHECK(runner.act(obs) == agent.act(obs));
  // A format newer than this hympo's is refused, naming the versions.
  const std::string v9 = io::seal(io::Kind::policy, io::policy_payload(agent.learner().policy(), env.spec()), 9);
  CHECK_THROWS_WITH(PolicyRunner<PMSpace>::from_bytes(v9, "v9"), Catch::Contains("policy format version 9"));
}

TEST_CASE("PolicyRunner::sample draws from the policy: frequencies and moments", "[policy]") {
  // A fresh network: head weights ~ 0, so the distribution is the initial one at every
  // observation: Gaussian mean ~ 0, sigma = init_std = 0.5, categorical prior (0.2, 0.8).
  EnvSpec spec = toy::PointMass{}.spec();
  spec.action_low(0) = -100;  // no clipping, to compare raw moments
  spec.action_high(0) = 100;
  PolicyConfig pc;
  pc.hidden = {8};
  pc.init_std = 0.5;
  pc.initial_probs = {{0.2, 0.8}};
  PolicyNetwork<PMSpace> net(2, pc);
  Rng init(1);
  net.init(init);
  PolicyRunner<PMSpace> runner(net, spec);
  Rng rng(11);
  const int n = 20000;
  double sum = 0, sum2 = 0;
  int ones = 0;
  VectorX obs = VectorX::Constant(2, 0.1f);
  const double mode = runner.act(obs).continuous(0);
  for (int i = 0; i < n; ++i) {
    const auto& a = runner.sample(obs, rng);
    sum += a.continuous(0);
    sum2 += a.continuous(0) * a.continuous(0);
    ones += a.discrete[0];
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  // Standard errors: mean 0.5/sqrt(n) = 0.0035, variance 0.25*sqrt(2/n) = 0.0025,
  // frequency sqrt(0.16/n) = 0.0028; tolerances are about 4 standard errors.
  CHECK(std::abs(mean - mode) < 0.015);
  CHECK(std::abs(var - 0.25) < 0.01);
  CHECK(std::abs(static_cast<double>(ones) / n - 0.8) < 0.012);
  CHECK(runner.act(obs).discrete[0] == 1);  // the mode is the argmax
}

TEST_CASE("Bad policy files and bad observations fail clearly", "[policy]") {
  const fs::path dir = policy_dir(), file = dir / "good.policy", bad = dir / "bad.policy";
  toy::PointMass env;
  Agent<toy::PointMass> agent(env.spec(), policy_tiny(), 5);
  agent.export_policy(file.string());
  const std::string good = slurp(file);
  auto message = [&](const std::string& bytes) -> std::string {
    spit(bad, bytes);
    try {
      PolicyRunner<PMSpace>::load(bad.string());
    } catch (const Error& e) {
      return e.what();
    }
    return "(loaded)";
  };
  CHECK_THAT(message(good.substr(0, good.size() / 2)), Catch::Contains("truncated"));
  std::string flipped = good;
  flipped[flipped.size() - 7] ^= 0x10;
  CHECK_THAT(message(flipped), Catch::Contains("checksum"));
  std::string version = good;
  version[8] = 9;  // the format version's low byte
  CHECK_THAT(message(version), Catch::Contains("version"));
  // A checkpoint is not a policy.
  agent.save((dir / "agent.hympo").string());
  CHECK_THAT(message(slurp(dir / "agent.hympo")), Catch::Contains("checkpoint"));
  // Another action space.
  CHECK_THROWS_WITH(PolicyRunner<Continuous<1>>::load(file.string()), Catch::Contains("action space"));
  CHECK_THROWS_AS(PolicyRunner<PMSpace>::load((dir / "missing").string()), IoError);

  auto runner = PolicyRunner<PMSpace>::load(file.string());
  VectorX nan_obs(2);
  nan_obs << 0.0f, std::numeric_limits<float>::quiet_NaN();
  CHECK_THROWS_WITH(runner.act(nan_obs), Catch::Contains("observation[1]"));
  CHECK_THROWS_AS(runner.act(VectorX::Zero(3)), DimensionError);
}
