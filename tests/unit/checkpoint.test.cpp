// SPDX-License-Identifier: Apache-2.0
// Checkpoints: exact resume (bit-identical updates against an uninterrupted run), periodic
// checkpoints inside train(), clear errors for truncated, corrupt, wrong-version, wrong-space
// and mismatched-config files, atomic saves that survive SIGKILL at random moments.
#include <catch2/catch.hpp>

#include <hympo/hympo.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "files.hpp"
#include "toy_envs.hpp"

using namespace hympo;
namespace fs = std::filesystem;

namespace {
AgentConfig ckpt_tiny() {
  AgentConfig c = AgentConfig::small();
  c.policy.hidden = {16, 16};
  c.critic.hidden = {16, 16};
  c.batch_size = 16;
  c.warmup_steps = 100;
  c.mpo.target_update_period = 30;
  c.replay.capacity = 5000;
  return c;
}
struct CkptRecorder {
  std::vector<UpdateStats> stats;
  std::vector<double> returns;
  void on_update(const UpdateStats& s) { stats.push_back(s); }
  void on_episode(const EpisodeInfo& e) { returns.push_back(e.episode_return); }
};
fs::path ckpt_dir() { return testfiles::temp_dir("ckpt"); }
using testfiles::slurp;
using testfiles::spit;
/// The same task with a continuous-only action space: another space signature.
struct PointMassContinuous {
  using action_space = Continuous<1>;
  toy::PointMass inner;
  EnvSpec spec() const { return inner.spec(); }
  TimeStep reset(Rng& rng) { return inner.reset(rng); }
  TimeStep step(const Action<action_space>& a) {
    Action<toy::PointMass::action_space> b;
    b.continuous = a.continuous;
    b.discrete[0] = 1;
    return inner.step(b);
  }
};
}  // namespace

TEST_CASE("Resume is exact: train(N), save, load, train(M) equals train(N + M)", "[checkpoint]") {
  const fs::path dir = ckpt_dir(), file = dir / "a.hympo";
  toy::PointMass env_a, env_b, eval_a, eval_b;
  const AgentConfig cfg = ckpt_tiny();
  TrainOptions o = toy::quiet();
  o.eval_every = 80;
  o.eval_episodes = 2;
  Agent<toy::PointMass> uninterrupted(env_a.spec(), cfg, 9, o);
  CkptRecorder ra;
  const TrainResult full = uninterrupted.train(env_a, eval_a, 640, ra);

  Agent<toy::PointMass> first(env_b.spec(), cfg, 9, o);
  const TrainResult half = first.train(env_b, eval_b, 320);  // 320 = 8 episodes of 40 steps: ends between episodes
  REQUIRE(first.between_episodes());
  first.save(file.string());
  Agent<toy::PointMass> resumed = Agent<toy::PointMass>::load(file.string(), o);
  CHECK(resumed.total_env_steps() == 320);
  CHECK(resumed.total_episodes() == 8);
  CHECK(resumed.train_return() == half.train_return);
  CkptRecorder rb;
  const TrainResult rest = resumed.train(env_b, eval_b, 320, rb);

  // 640 - 100 + 1 updates in all; the resumed run made the last 320 of them.
  REQUIRE(ra.stats.size() == 541);
  REQUIRE(rb.stats.size() == 320);
  CHECK(std::vector<UpdateStats>(ra.stats.end() - 320, ra.stats.end()) == rb.stats);
  CHECK(std::vector<double>(ra.returns.end() - 8, ra.returns.end()) == rb.returns);
  CHECK(uninterrupted.learner().policy().params().value == resumed.learner().policy().params().value);
  // The run's figures are the uninterrupted run's: totals, the last 10 episodes' mean.
  CHECK(rest.total_env_steps == full.total_env_steps);
  CHECK(rest.total_episodes == full.total_episodes);
  CHECK(rest.train_return == full.train_return);
  CHECK(rest.learner_steps == full.learner_steps);
  CHECK(rest.eval_return == full.eval_return);
  // Periodic evaluations at the same absolute env steps with the same results.
  REQUIRE(full.evals.size() == 8);
  REQUIRE(rest.evals.size() == 4);
  for (int i = 0; i < 4; ++i) {
    CHECK(rest.evals[static_cast<std::size_t>(i)].env_steps == full.evals[static_cast<std::size_t>(i + 4)].env_steps);
    CHECK(rest.evals[static_cast<std::size_t>(i)].mean_return ==
          full.evals[static_cast<std::size_t>(i + 4)].mean_return);
  }
  fs::remove_all(dir);
}

TEST_CASE("Resume is exact with observation normalisation on", "[checkpoint][normalizer]") {
  const fs::path dir = ckpt_dir(), file = dir / "n.hympo";
  toy::PointMass env_a, env_b;
  AgentConfig cfg = ckpt_tiny();
  cfg.normalize_observations = true;
  cfg.normalization_clip = 5.0;
  Agent<toy::PointMass> uninterrupted(env_a.spec(), cfg, 4, toy::quiet());
  CkptRecorder ra;
  uninterrupted.train(env_a, 480, ra);
  Agent<toy::PointMass> first(env_b.spec(), cfg, 4, toy::quiet());
  first.train(env_b, 240);
  REQUIRE(first.between_episodes());
  first.save(file.string());
  Agent<toy::PointMass> resumed = Agent<toy::PointMass>::load(file.string(), toy::quiet());
  CkptRecorder rb;
  resumed.train(env_b, 240, rb);
  REQUIRE(rb.stats.size() == 240);
  CHECK(std::vector<UpdateStats>(ra.stats.end() - 240, ra.stats.end()) == rb.stats);
  CHECK(uninterrupted.learner().policy().params().value == resumed.learner().policy().params().value);
  const Eigen::Vector2f obs(0.3f, -0.2f);
  CHECK(uninterrupted.act(obs) == resumed.act(obs));
  // Normalisation changes what is learned: the same seed without it trains differently.
  cfg.normalize_observations = false;
  Agent<toy::PointMass> plain(env_a.spec(), cfg, 4, toy::quiet());
  CkptRecorder rc;
  toy::PointMass env_c;
  plain.train(env_c, 480, rc);
  CHECK_FALSE(rc.stats == ra.stats);
  fs::remove_all(dir);
}

TEST_CASE("checkpoint_every writes at episode ends - resuming the last one finishes the run identically",
          "[checkpoint]") {
  const fs::path dir = ckpt_dir(), file = dir / "periodic.hympo";
  TrainOptions o = toy::quiet();
  o.checkpoint_every = 150;
  o.checkpoint_path = file.string();
  toy::PointMass env_a, env_b;
  Agent<toy::PointMass> a(env_a.spec(), ckpt_tiny(), 4, o);
  a.train(env_a, 500);
  // Checkpoints at the first episode end at or after 150, 300, 450: steps 160, 320, 480.
  Agent<toy::PointMass> b = Agent<toy::PointMass>::load(file.string());
  CHECK(b.total_env_steps() == 480);
  b.train(env_b, 20);
  CHECK(a.learner().policy().params().value == b.learner().policy().params().value);
  CHECK(a.learner().critic().params().value == b.learner().critic().params().value);
  fs::remove_all(dir);
}

TEST_CASE("Bad checkpoint files fail with an error that says what is wrong", "[checkpoint]") {
  const fs::path dir = ckpt_dir(), good = dir / "good.hympo", bad = dir / "bad.hympo";
  toy::PointMass env;
  Agent<toy::PointMass> a(env.spec(), ckpt_tiny(), 2, toy::quiet());
  a.train(env, 200);
  a.save(good.string());
  const std::string bytes = slurp(good);
  REQUIRE(bytes.size() > 100);
  using A = Agent<toy::PointMass>;
  auto fails_with = [&](const std::string& content, const std::string& what) {
    spit(bad, content);
    CHECK_THROWS_AS(A::load(bad.string()), CheckpointError);
    CHECK_THROWS_WITH(A::load(bad.string()), Catch::Contains(what));
  };
  fails_with(bytes.substr(0, bytes.size() - 7), "truncated");
  fails_with(bytes.substr(0, 20), "shorter than the 40-byte header");
  std::string flipped = bytes;
  flipped[bytes.size() / 2] = static_cast<char>(flipped[bytes.size() / 2] ^ 0x10);
  fails_with(flipped, "checksum mismatch");
  std::string version = bytes;
  version[8] = 7;  // format version 7
  fails_with(version, "format version 7");
  std::string kind = bytes;
  kind[12] = 2;  // a policy file's kind
  fails_with(kind, "is a policy file, expected a checkpoint file");
  fails_with("not a checkpoint at all, just some text that is long enough for a header", "bad magic");
  CHECK_THROWS_AS(A::load((dir / "missing.hympo").string()), IoError);
  // Another action space: the same observation size and bounds, no discrete gear.
  CHECK_THROWS_WITH(Agent<PointMassContinuous>::load(good.string()), Catch::Contains("action space"));
  // The run options are not stored: a loaded agent takes the ones it is given.
  TrainOptions run = toy::quiet();
  run.eval_every = 1000;
  const A b = A::load(good.string(), run);
  CHECK(b.options().eval_every == 1000);
  CHECK(b.config().batch_size == ckpt_tiny().batch_size);
  CHECK(first_difference(b.config(), a.config()).empty());
  fs::remove_all(dir);
}

TEST_CASE("A checkpoint of the previous format (version 1, hympo 0.1) fails with a clear version error",
          "[checkpoint]") {
  // tests/data/pendulum_v1.hympo: written by hympo_pendulum at 12963dc (--steps 400 --config
  // tests/data/pendulum_tiny.json --checkpoint-every 200).
  const std::string path = std::string(HYMPO_TEST_DATA) + "/pendulum_v1.hympo";
  REQUIRE(fs::exists(path));
  struct Gears {
    using action_space = HybridSpace<Continuous<1>, Categorical<2>>;
    EnvSpec spec() const { return {}; }
    TimeStep reset(Rng&) { return {}; }
    TimeStep step(const Action<action_space>&) { return {}; }
  };
  CHECK_THROWS_AS(Agent<Gears>::load(path), CheckpointError);
  CHECK_THROWS_WITH(Agent<Gears>::load(path), Catch::Contains("checkpoint format version 1") &&
                                                  Catch::Contains("reads version 3 to 6") &&
                                                  Catch::Contains("older hympo"));
}

TEST_CASE("A failed save leaves the previous checkpoint intact and no temporary file", "[checkpoint]") {
  const fs::path dir = ckpt_dir(), file = dir / "keep.hympo";
  toy::PointMass env;
  Agent<toy::PointMass> a(env.spec(), ckpt_tiny(), 2, toy::quiet());
  a.save(file.string());
  const std::string before = slurp(file);
  // The target is a non-empty directory: the rename fails after the data were written.
  const fs::path blocker = dir / "blocker.hympo";
  fs::create_directories(blocker / "x");
  CHECK_THROWS_AS(a.save(blocker.string()), IoError);
  CHECK_THROWS_WITH(a.save(blocker.string()), Catch::Contains("rename"));
  CHECK(fs::is_directory(blocker / "x"));
  CHECK_THROWS_AS(a.save((dir / "no" / "such" / "dir.hympo").string()), IoError);
  for (const auto& e : fs::directory_iterator(dir))
    CHECK(e.path().filename().string().find(".tmp.") == std::string::npos);
  CHECK(slurp(file) == before);
  fs::remove_all(dir);
}

TEST_CASE("A process killed (SIGKILL) while saving always leaves a checkpoint that loads", "[checkpoint][kill]") {
  const fs::path dir = ckpt_dir(), file = dir / "killed.hympo";
  toy::PointMass env;
  Agent<toy::PointMass> a(env.spec(), ckpt_tiny(), 6, toy::quiet());
  a.train(env, 300);  // a replay with content: a file of some size
  a.save(file.string());
  for (int round = 0; round < 8; ++round) {
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {  // child: save over and over until killed
      for (;;) a.save(file.string());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(3 + 7 * round));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    CHECK(WIFSIGNALED(status));
    const Agent<toy::PointMass> b = Agent<toy::PointMass>::load(file.string());
    CHECK(b.total_env_steps() == 300);
    CHECK(b.learner().policy().params().value == a.learner().policy().params().value);
  }
  fs::remove_all(dir);
}
