// SPDX-License-Identifier: Apache-2.0
// Hostile input (issue 18): forged checkpoint contents behind a valid checksum, counters at
// INT64_MAX, policies and observations that would produce NaN commands, files that are not
// files, and the temporary files a killed save leaves behind.
#include <catch2/catch.hpp>

#include <hympo/hympo.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "files.hpp"
#include "toy_envs.hpp"

using namespace hympo;
namespace fs = std::filesystem;

namespace {
using PMSpace = toy::PointMass::action_space;  // Continuous<1> + Categorical<2>

// A replay state in SequenceReplay::save_state's layout, with every value chosen by the test:
// 2-d observations, capacity 10, sequences of 2, `ids` the episode id of each used slot.
struct ForgedReplay {
  std::int64_t head = 6, episode = 1, valid = 4, added = 4;
  std::vector<std::int64_t> ids{0, 0, 0, 1, 1, 1};
  int action = 1;
  float obs = 0.5f;
  std::string bytes() const {
    io::Writer w;
    for (std::int64_t v : {std::int64_t{2}, std::int64_t{10}, std::int64_t{2}, head, episode, valid, added}) w.put(v);
    w.put<std::uint8_t>(0);
    const Index used = static_cast<Index>(ids.size());
    w.matrix(MatrixXT<float>::Constant(2, used, obs));
    w.matrix(Eigen::Matrix<float, 1, Eigen::Dynamic>::Zero(1, used));
    w.matrix(Eigen::Matrix<int, 1, Eigen::Dynamic>::Constant(1, used, action));
    w.matrix(RowVectorXT<float>::Zero(used));
    w.matrix(RowVectorXT<float>::Ones(used));
    w.matrix(RowVectorXT<float>::Constant(used, -1.0f));
    w.bytes(ids.data(), sizeof(std::int64_t) * ids.size());
    w.put<std::uint8_t>(0);  // no action masks (checkpoint format 4)
    return w.data();
  }
};
void load(const ForgedReplay& f) {
  SequenceReplay<PMSpace> replay(2, 10, 2);
  const std::string b = f.bytes();
  io::Reader r(b, "forged");
  replay.load_state(r);
}
}  // namespace

TEST_CASE("A forged replay is refused, naming what is inconsistent", "[hostile][checkpoint]") {
  CHECK_NOTHROW(load(ForgedReplay{}));  // the honest file: 2 closed episodes of 3 slots, 2 starts each
  ForgedReplay bad_action;
  bad_action.action = 5;  // >= K = 2: an out-of-bounds read in the learner's categorical
  CHECK_THROWS_WITH(load(bad_action), Catch::Contains("discrete action 5 in dimension 0, which has 2 choices"));
  ForgedReplay all_different;              // every slot its own episode, yet 4 sequences declared:
  all_different.ids = {0, 1, 2, 3, 4, 5};  // sampling would search for ever
  all_different.episode = 5;
  CHECK_THROWS_WITH(load(all_different), Catch::Contains("declares 4 sampleable sequences, its slots hold 0"));
  ForgedReplay huge;
  huge.head = std::numeric_limits<std::int64_t>::max();
  CHECK_THROWS_WITH(load(huge), Catch::Contains("inconsistent replay counters"));
  ForgedReplay nan_obs;
  nan_obs.obs = std::numeric_limits<float>::quiet_NaN();
  CHECK_THROWS_WITH(load(nan_obs), Catch::Contains("non-finite observation"));
  ForgedReplay falling;
  falling.ids = {0, 0, 1, 1, 0, 1};
  CHECK_THROWS_WITH(load(falling), Catch::Contains("episode ids are inconsistent"));
}

TEST_CASE("Run and learner counters at INT64_MAX are refused", "[hostile][checkpoint]") {
  io::Writer w;
  w.put<std::int64_t>(std::numeric_limits<std::int64_t>::max());
  w.put<std::int64_t>(0);
  w.put<std::uint64_t>(0);
  w.put<double>(0);
  w.put<double>(0);
  RunState s;
  io::Reader r(w.data(), "forged");
  CHECK_THROWS_WITH(s.load_state(r), Catch::Contains("impossible env step count"));
  RateLimiter l(0, 1);
  io::Writer lw;
  lw.put<std::int64_t>(std::numeric_limits<std::int64_t>::max());
  lw.put<std::int64_t>(0);
  io::Reader lr(lw.data(), "forged");
  CHECK_THROWS_WITH(l.load_state(lr), Catch::Contains("impossible rate-limiter counts"));
}

TEST_CASE("A random generator state that no generator reaches is refused at load", "[hostile][checkpoint]") {
  // All-zero xoshiro256** state: the generator would emit zeros for ever, and the replay's
  // uniform_int would reject every draw (a hang that Ctrl-C in Python cannot break).
  auto forged = [](std::array<std::uint64_t, 4> s, double spare) {
    io::Writer w;
    for (auto x : s) w.put<std::uint64_t>(x);
    w.put<double>(spare);
    w.put<std::uint8_t>(1);
    return w.data();
  };
  auto read = [](const std::string& b) {
    Rng g(1);
    io::Reader r(b, "forged");
    io::get_rng(r, g);
    return g;
  };
  CHECK_THROWS_WITH(read(forged({0, 0, 0, 0}, 0.0)), Catch::Contains("all four state words are zero"));
  CHECK_THROWS_WITH(read(forged({1, 2, 3, 4}, std::numeric_limits<double>::infinity())),
                    Catch::Contains("spare normal is not finite"));
  // A state that one word makes non-zero loads and draws numbers that are not all zero.
  Rng g = read(forged({0, 0, 0, 1}, 0.5));
  CHECK(g.normal() == 0.5);
  bool nonzero = false;
  for (int i = 0; i < 8; ++i) nonzero = nonzero || g.next_u64() != 0;
  CHECK(nonzero);
}

TEST_CASE("A policy with huge weights gives a finite action or an error, never NaN", "[hostile][policy]") {
  toy::PointMass env;
  PolicyConfig pc;
  pc.hidden = {8};
  PolicyNetwork<PMSpace> net(2, pc);
  Rng rng(1);
  net.init(rng);
  net.params().value.setConstant(1e30f);
  PolicyRunner<PMSpace> runner(net, env.spec());
  VectorX obs(2);
  obs << 0.3f, -0.2f;
  bool finite_or_error = false;
  try {
    const auto& a = runner.act(obs);
    finite_or_error = a.continuous.allFinite();
  } catch (const NumericalError& e) {
    finite_or_error = true;
    CHECK_THAT(e.what(), Catch::Contains("NaN") || Catch::Contains("not finite"));
  }
  CHECK(finite_or_error);
  Eigen::VectorXd huge(2);
  huge << 1e300, 0.0;
  CHECK_THROWS_AS(runner.act(huge), EnvironmentError);
}

TEST_CASE("A discrete-only policy with NaN logits raises NumericalError instead of acting 0", "[hostile][policy]") {
  // No continuous dimension, so clip_to_bounds has nothing to refuse: before the logit check
  // the argmax of NaN logits returned choice 0 and the policy "worked".
  using Space = HybridSpace<Categorical<3>, Categorical<2>>;
  SpaceSpec spec;
  spec.name = "discrete";
  spec.observation_dims = 2;
  PolicyConfig pc;
  pc.hidden = {8};
  PolicyNetwork<Space> net(2, pc);
  Rng rng(1);
  net.init(rng);
  PolicyRunner<Space> sane(net, spec);
  VectorX obs(2);
  obs << 0.3f, -0.2f;
  CHECK_NOTHROW(sane.act(obs));
  net.params().value.setConstant(std::numeric_limits<float>::quiet_NaN());  // a learner that diverged
  PolicyRunner<Space> runner(net, spec);
  CHECK_THROWS_AS(runner.act(obs), NumericalError);
  CHECK_THROWS_WITH(runner.act(obs), Catch::Contains("discrete: PolicyRunner: categorical logit[0] is NaN"));
}

TEST_CASE("Clipping refuses a NaN action", "[hostile]") {
  toy::PointMass env;
  Action<PMSpace> a;
  a.continuous(0) = std::numeric_limits<float>::quiet_NaN();
  a.discrete[0] = 0;
  CHECK_THROWS_WITH(clip_to_bounds(env.spec(), a, "test"),
                    Catch::Contains("point-mass: test: continuous action[0] is NaN"));
}

TEST_CASE("Reading a directory or an endless device fails at once with a clear error", "[hostile][io]") {
  const fs::path dir = testfiles::temp_dir("hostile_io");
  CHECK_THROWS_WITH(io::read_file(dir.string()), Catch::Contains("is a directory"));
  using A = Agent<toy::PointMass>;
  CHECK_THROWS_WITH(A::load("/dev/zero"), Catch::Contains("bad magic"));
  // A header that claims a payload of 2^50 bytes is refused before reading it.
  io::Writer w;
  w.bytes(io::kMagic, sizeof io::kMagic);
  for (std::uint32_t v : {2u, 1u, io::kByteOrderMark, 0u}) w.put(v);
  w.put<std::uint64_t>(std::uint64_t{1} << 50);
  w.put<std::uint64_t>(0);
  testfiles::spit(dir / "huge.hympo", w.data());
  CHECK_THROWS_WITH(A::load((dir / "huge.hympo").string()), Catch::Contains("payload of 1125899906842624 bytes"));
  fs::remove_all(dir);
}

TEST_CASE("A save removes the temporary files that killed saves left behind", "[hostile][io]") {
  const fs::path dir = testfiles::temp_dir("hostile_tmp");
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);  // a pid that no longer exists
  const fs::path stale = dir / (".a.hympo.tmp." + std::to_string(child));
  const fs::path other = dir / ".b.hympo.tmp.1";  // another file's, and pid 1 is alive
  testfiles::spit(stale, "half a checkpoint");
  testfiles::spit(other, "x");
  toy::PointMass env;
  Agent<toy::PointMass> agent(env.spec(), toy::tiny_config(), 1, toy::quiet());
  agent.save((dir / "a.hympo").string());
  CHECK_FALSE(fs::exists(stale));
  CHECK(fs::exists(other));
  CHECK(fs::exists(dir / "a.hympo"));
  fs::remove_all(dir);
}

TEST_CASE("A configuration beyond the machine's memory is refused with the figures, not a bad_alloc",
          "[hostile][config]") {
  // Each passed validation, then failed with a bare std::bad_alloc (65,536-unit layers after
  // taking more than 14 GB). The estimate counts the networks' copies, the learner step's
  // workspace and the replay; this machine has far less than these need.
  if (physical_memory_bytes() <= 0) {
    WARN("physical memory unknown here: the check is not made");
    return;
  }
  toy::PointMass env;
  AgentConfig wide = toy::tiny_config();
  wide.policy.hidden = {65536, 65536};
  wide.critic.hidden = {65536, 65536};
  CHECK_THROWS_WITH((Agent<toy::PointMass>(env.spec(), wide, 1)),
                    Catch::Contains("of network parameters") && Catch::Contains("this machine has"));
  AgentConfig big_batch = toy::tiny_config();
  big_batch.batch_size = Index(1) << 24;
  CHECK_THROWS_WITH((Agent<toy::PointMass>(env.spec(), big_batch, 1)),
                    Catch::Contains("of learner workspace") && Catch::Contains("this machine has"));
  // The estimate is of the right size: the paper-sized step (batch 512 x 6, 20 samples,
  // 500-500-500 networks) peaked at 1.05 GB resident in hympo_learner_bench.
  AgentConfig paper = AgentConfig::small();
  paper.batch_size = 512;
  paper.replay.sequence_length = 6;
  paper.replay.capacity = 1000;
  paper.policy.hidden = paper.critic.hidden = {500, 500, 500};
  EnvSpec s = env.spec();
  s.observation_dims = 8;
  const double gb = estimate_memory<PMSpace>(s, paper).total() / 1e9;
  CHECK(gb > 1.0);
  CHECK(gb < 2.0);
}

TEST_CASE("A checkpoint with non-finite network parameters is refused at load", "[hostile][checkpoint]") {
  const auto dir = testfiles::temp_dir("hostile_nan_params");
  toy::PointMass env;
  Agent<toy::PointMass> agent(env.spec(), toy::tiny_config(), 3);
  agent.learner().policy().params().value(0, 0) = std::numeric_limits<float>::quiet_NaN();
  const auto path = (dir / "nan.hympo").string();
  agent.save(path);
  CHECK_THROWS_WITH(Agent<toy::PointMass>::load(path), Catch::Contains("holds non-finite network parameters"));
}
