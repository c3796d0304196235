// SPDX-License-Identifier: Apache-2.0
// Action masks from the environment (TimeStep::action_mask) through the whole agent: the
// actor samples among the valid choices, replay stores each observation's mask and samples it
// in the observations' layout (padding repeats the last one), checkpoints carry it (format 4 on;
// a version-3 file still loads), the MPI chunk carries it, evaluation takes the mode among the
// valid choices, and a bad mask is an EnvironmentError naming the step and the dimension. An
// agent on a bandit whose best arm is masked in one state never chooses a masked arm, in
// training (single and threaded loop) or evaluation, and learns the best valid arm. Uniform
// exploration (AgentConfig::uniform_exploration) draws among the valid choices too, and
// stores the mixture's behaviour log-prob (checked against an independent computation).
#include <catch2/catch.hpp>

#include <hympo/dist/message.hpp>
#include <hympo/hympo.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "files.hpp"
#include "toy_envs.hpp"

using namespace hympo;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {
/// Four arms worth 0.1, 0.4, 0.7 and 1.0, plus a small cost on a continuous command; two
/// states, observed one-hot and drawn each step. State 0 masks arm 0, state 1 masks arm 3 (the
/// best), so the best valid arms are 3 and 2. Episodes of 5 steps. `violations` counts the
/// masked arms the agent chose (it never should). `bad` makes the masks wrong on purpose.
struct MaskedArms {
  using action_space = HybridSpace<Continuous<1>, Categorical<4>>;
  enum class Bad { none, size, all_masked };
  Bad bad = Bad::none;
  int state = 0, t = 0;
  std::int64_t violations = 0, steps = 0;
  Rng rng{11};
  EnvSpec spec() const {
    EnvSpec s;
    s.name = "masked-arms";
    s.observation_dims = 2;
    s.action_low = VectorX::Constant(1, -1.0f);
    s.action_high = VectorX::Constant(1, 1.0f);
    return s;
  }
  static ChoiceMask mask_of(int s) {
    ChoiceMask m = ChoiceMask::Ones(4);
    m(s == 0 ? 0 : 3) = 0;
    return m;
  }
  static VectorX obs_of(int s) {
    VectorX o = VectorX::Zero(2);
    o(s) = 1.0f;
    return o;
  }
  TimeStep observe(StepType type, double reward) {
    state = rng.uniform_int(2) == 0 ? 0 : 1;
    TimeStep ts{type, reward, 1.0, obs_of(state)};
    ts.action_mask = mask_of(state);
    if (bad == Bad::size && steps >= 3) ts.action_mask = ChoiceMask::Ones(3);
    if (bad == Bad::all_masked && steps >= 3) ts.action_mask.setZero();
    return ts;
  }
  TimeStep reset(Rng& r) {
    rng = Rng(r.uniform_int(1u << 30));
    t = 0;
    return observe(StepType::first, 0.0);
  }
  TimeStep step(const Action<action_space>& a) {
    const int arm = a.discrete[0];
    if (mask_of(state)(arm) == 0) ++violations;
    ++steps;
    const double reward = 0.1 + 0.3 * arm - 0.05 * static_cast<double>(a.continuous(0) * a.continuous(0));
    return observe(++t >= 5 ? StepType::last : StepType::mid, reward);
  }
};
static_assert(Environment<MaskedArms>);

AgentConfig arms_config() {
  AgentConfig c = toy::tiny_config(32, 32, 200);
  c.mpo.target_update_period = 25;
  return c;
}

/// One column of a mask matrix as a ChoiceMask.
ChoiceMask mask_column(const ActionMask& m, Index c) { return m.col(c); }
}  // namespace

TEST_CASE("Masks from the environment: no masked arm is ever chosen and the best valid arm is learned",
          "[masks][agent]") {
  for (const bool threaded : {false, true}) {
    INFO("threaded " << threaded);
    MaskedArms env, eval_env;
    Agent<MaskedArms> agent(env.spec(), arms_config(), 3, toy::quiet(threaded));
    agent.train(env, 3000);
    CHECK(env.steps == 3000);
    CHECK(env.violations == 0);
    CHECK(agent.core().replay.masked());
    // Evaluation takes the mode among each state's valid arms.
    const double ret = agent.evaluate(eval_env, 20);
    CHECK(eval_env.violations == 0);
    CHECK(eval_env.steps == 100);
    // The best valid arms: 3 in state 0, 2 in state 1 (arm 3 masked there).
    CHECK(agent.act(MaskedArms::obs_of(0), MaskedArms::mask_of(0)).discrete[0] == 3);
    CHECK(agent.act(MaskedArms::obs_of(1), MaskedArms::mask_of(1)).discrete[0] == 2);
    // Per step 0.85 at best (1.0 and 0.7, each state half the time, the command near 0);
    // 5 steps an episode, minus sampling noise of the states over 20 episodes.
    CHECK(ret > 5 * 0.75);
  }
}

TEST_CASE("Masks from the environment: a mask of another size or with a dimension all masked is named",
          "[masks][agent]") {
  MaskedArms env;
  env.bad = MaskedArms::Bad::size;
  Agent<MaskedArms> a(env.spec(), arms_config(), 3, toy::quiet());
  CHECK_THROWS_WITH(a.train(env, 50), Contains("masked-arms at step 3") && Contains("action_mask has 3 entries") &&
                                          Contains("choices are 4 = 4"));
  MaskedArms env2;
  env2.bad = MaskedArms::Bad::all_masked;
  Agent<MaskedArms> b(env2.spec(), arms_config(), 3, toy::quiet());
  CHECK_THROWS_AS(b.train(env2, 50), EnvironmentError);
  CHECK_THROWS_WITH(b.train(env2, 50), Contains("masks every choice of categorical dimension 0 (4 choices)"));
}

TEST_CASE("Replay keeps each observation's mask and samples it in the observations' layout", "[masks][replay]") {
  using Space = HybridSpace<Continuous<1>, Categorical<3>, Categorical<2>>;
  SequenceReplay<Space> r(1, 64, 3);
  auto obs = [](int g) { return VectorX::Constant(1, static_cast<float>(g)); };
  // The mask of slot g: dimension 0's choice g % 3 masked; dimension 1 all valid.
  auto mask = [](int g) {
    ChoiceMask m = ChoiceMask::Ones(5);
    m(g % 3) = 0;
    return m;
  };
  Action<Space> a;
  a.continuous(0) = 0;
  // Episode 1 (slots 0..3) has no masks; episode 2 (slots 4..6) has them; 2 transitions, so
  // its sequences are padded.
  r.begin_episode(obs(0));
  for (int g = 1; g <= 3; ++g) {
    a.discrete = {0, 1};
    r.add(a, 0.0, 1.0, 0.0, obs(g));
  }
  r.end_episode();
  CHECK_FALSE(r.masked());
  r.begin_episode(obs(4), mask(4));
  CHECK(r.masked());
  for (int g = 5; g <= 6; ++g) {
    a.discrete = {(g - 1 + 1) % 3, 0};  // a valid choice at the observation it leaves
    r.add(a, 0.0, 1.0, 0.0, obs(g), mask(g));
  }
  r.end_episode();
  // A masked choice at its observation is refused.
  r.begin_episode(obs(7), mask(7));
  a.discrete = {7 % 3, 0};
  CHECK_THROWS_WITH(r.add(a, 0.0, 1.0, 0.0, obs(8), mask(8)), Contains("not a valid choice"));
  r.end_episode();

  SequenceBatch<Space> b;
  Rng rng(5);
  int masked_columns = 0;
  for (int k = 0; k < 20; ++k) {
    r.sample(rng, 8, b);
    REQUIRE(b.action_masks.rows() == 5);
    REQUIRE(b.action_masks.cols() == b.observations.cols());
    for (Index c = 0; c < b.observations.cols(); ++c) {
      const int g = static_cast<int>(b.observations(0, c));
      // Slots of the first episode: every choice valid; of the second: their own mask (a padded
      // column repeats the last observation, and its mask with it).
      const ChoiceMask want = g <= 3 ? ChoiceMask(ChoiceMask::Ones(5)) : mask(g);
      REQUIRE(mask_column(b.action_masks, c) == want);
      masked_columns += g > 3 ? 1 : 0;
    }
  }
  CHECK(masked_columns > 0);
}

TEST_CASE("Checkpoints carry the masks: a masked run resumed gives the bits of the run never stopped",
          "[masks][checkpoint]") {
  const fs::path dir = testfiles::temp_dir("mask_ckpt");
  const AgentConfig cfg = arms_config();
  MaskedArms e1, e2;
  Agent<MaskedArms> full(e1.spec(), cfg, 4, toy::quiet());
  full.train(e1, 600);
  Agent<MaskedArms> first(e2.spec(), cfg, 4, toy::quiet());
  first.train(e2, 300);  // 60 episodes of 5: between episodes
  first.save((dir / "m.hympo").string());
  Agent<MaskedArms> resumed = Agent<MaskedArms>::load((dir / "m.hympo").string(), toy::quiet());
  CHECK(resumed.core().replay.masked());
  MaskedArms e3 = e2;
  resumed.train(e3, 300);
  CHECK(resumed.core().learner.policy().params().value == full.core().learner.policy().params().value);
  CHECK(resumed.core().learner.critic().params().value == full.core().learner.critic().params().value);
  CHECK(e3.violations == 0);
  fs::remove_all(dir);
}

TEST_CASE("A replay whose stored action its mask forbids, or with a mask entry other than 0 or 1, is refused",
          "[masks][checkpoint]") {
  using Space = HybridSpace<Continuous<1>, Categorical<3>>;
  SequenceReplay<Space> r(1, 16, 2);
  ChoiceMask m = ChoiceMask::Ones(3);
  m(2) = 0;
  Action<Space> a;
  a.continuous(0) = 0;
  a.discrete[0] = 1;
  r.begin_episode(VectorX::Zero(1), m);
  r.add(a, 0.0, 1.0, 0.0, VectorX::Ones(1), m);
  r.add(a, 0.0, 0.0, 0.0, VectorX::Ones(1), m);
  r.end_episode();
  io::Writer w;
  r.save_state(w);
  auto load = [&](const std::string& bytes) {
    SequenceReplay<Space> q(1, 16, 2);
    io::Reader rd(bytes, "replay");
    q.load_state(rd);
    return q.masked();
  };
  CHECK(load(w.data()));
  // The masks are the section's last 3 x 3 bytes, slot 0's first: forbid slot 0's action 1.
  std::string bad = w.data();
  const std::size_t at = bad.size() - 9;
  bad[at + 1] = 0;
  CHECK_THROWS_WITH(load(bad), Contains("discrete action 1 in dimension 0, which its state's action mask forbids"));
  bad = w.data();
  bad[at + 2] = 2;
  CHECK_THROWS_WITH(load(bad), Contains("mask entry other than 0 or 1"));
  bad = w.data();
  bad[at + 6] = bad[at + 7] = bad[at + 8] = 0;
  CHECK_THROWS_WITH(load(bad), Contains("no valid choice in dimension 0"));
}

TEST_CASE("A checkpoint of format version 3 (no masks) still loads and resumes", "[masks][checkpoint]") {
  // tests/data/point_mass_v3.hympo: written at e2211ea by an Agent<toy::PointMass> with
  // checkpoint.test.cpp's ckpt_tiny configuration, seed 9, after 320 steps (g++ -O1).
  const std::string path = std::string(HYMPO_TEST_DATA) + "/point_mass_v3.hympo";
  REQUIRE(fs::exists(path));
  Agent<toy::PointMass> a = Agent<toy::PointMass>::load(path, toy::quiet());
  CHECK(a.total_env_steps() == 320);
  CHECK_FALSE(a.core().replay.masked());
  CHECK(a.core().replay.transitions_added() == 320);
  // Saved again it is a file of the current version that loads to the same state: both
  // continue alike.
  const fs::path dir = testfiles::temp_dir("v3");
  a.save((dir / "current.hympo").string());
  Agent<toy::PointMass> b = Agent<toy::PointMass>::load((dir / "current.hympo").string(), toy::quiet());
  toy::PointMass ea, eb;
  a.train(ea, 160);
  b.train(eb, 160);
  CHECK(a.core().learner.policy().params().value == b.core().learner.policy().params().value);
  CHECK(std::isfinite(a.evaluate(ea, 3)));
  fs::remove_all(dir);
}

TEST_CASE("An MPI chunk carries the masks, and one whose action its mask forbids is refused", "[masks][dist]") {
  using Space = HybridSpace<Continuous<1>, Categorical<3>>;
  dist::Chunk<Space> c;
  c.end = dist::ChunkEnd::finished;
  ChoiceMask m0 = ChoiceMask::Ones(3), m1 = ChoiceMask::Ones(3);
  m0(0) = 0;
  m1(2) = 0;
  c.begin(VectorX::Zero(2), m0);
  Action<Space> a;
  a.continuous(0) = 0.5f;
  for (int i = 0; i < 20; ++i) {  // past the first storage of 16 columns
    a.discrete[0] = i == 0 ? 1 : (i % 2 == 0 ? 0 : 1);
    c.add(a, 1.0, 1.0, -1.0, VectorX::Ones(2), i % 2 == 0 ? m1 : ChoiceMask());
  }
  const auto d = dist::decode_chunk<Space>(dist::encode(c, 2), 2, "test");
  REQUIRE(d.masked);
  CHECK(d.first_mask == m0);
  for (int i = 0; i < 20; ++i) CHECK(ChoiceMask(d.next_mask(i)) == (i % 2 == 0 ? m1 : ChoiceMask(ChoiceMask::Ones(3))));
  // Action 2 after an observation that masks it.
  dist::Chunk<Space> bad = c;
  bad.actions[3].discrete[0] = 2;  // leaves observation 2 (the next of transition 2: m1)
  CHECK_THROWS_WITH(dist::decode_chunk<Space>(dist::encode(bad, 2), 2, "test"),
                    Contains("discrete action 2 in dimension 0, which its state's action mask forbids"));
  // A chunk without masks has none.
  dist::Chunk<Space> plain;
  plain.add(a, 1.0, 1.0, -1.0, VectorX::Ones(2));
  CHECK_FALSE(dist::decode_chunk<Space>(dist::encode(plain, 2), 2, "test").masked);
}

// --- Uniform exploration (AgentConfig::uniform_exploration), which draws among the valid
// choices: the actor's draws and the behaviour log-prob it stores.
namespace {
/// What the actor hands to replay, kept.
struct KeepingSink {
  std::vector<Action<MaskedArms::action_space>> actions;
  std::vector<double> logps;
  std::vector<VectorX> observations;  ///< the observation each action was taken at
  std::vector<ChoiceMask> masks;      ///< and its mask
  VectorX last_obs;
  ChoiceMask last_mask;
  template <class O, class M>
  void begin_episode(const O& o, const M& m) {
    last_obs = o;
    last_mask = m;
  }
  template <class O, class M>
  void add(const Action<MaskedArms::action_space>& a, double, double, double logp, const O& o, const M& m) {
    actions.push_back(a);
    logps.push_back(logp);
    observations.push_back(last_obs);
    masks.push_back(last_mask);
    last_obs = o;
    last_mask = m;
  }
  void end_episode() {}
  template <class O>
  void normalize(O&) {}
};

KeepingSink explore_arms(UniformExploration uniform, int steps) {
  MaskedArms env;
  Actor<MaskedArms> actor(env.spec(), arms_config().policy, 21, uniform);
  KeepingSink sink;
  std::int64_t n = 0;
  for (int i = 0; i < steps; ++i) actor.step(env, sink, n, false);
  return sink;
}
}  // namespace

TEST_CASE("Uniform exploration: draws are uniform within the bounds and among the valid choices only",
          "[masks][exploration]") {
  // e = 0.999: a thousandth of the draws are the policy's (an untrained one, near the middle).
  const int n = 6000;
  const KeepingSink s = explore_arms(0.999, n);
  REQUIRE(s.actions.size() == static_cast<std::size_t>(n));
  double sum = 0, sq = 0;
  std::vector<int> count(4, 0);
  int masked = 0;
  for (std::size_t i = 0; i < s.actions.size(); ++i) {
    const double c = s.actions[i].continuous(0);
    CHECK((c >= -1.0 && c <= 1.0));
    sum += c;
    sq += c * c;
    const int arm = s.actions[i].discrete[0];
    ++count[static_cast<std::size_t>(arm)];
    masked += s.masks[i](arm) == 0;
  }
  CHECK(masked == 0);
  // U(-1, 1): mean 0 and variance 1/3; the sample mean's sd is 0.577 / sqrt(6000) = 0.0075,
  // the variance's about 0.0038: 5 sd.
  CHECK(std::abs(sum / n) < 0.04);
  CHECK(std::abs(sq / n - 1.0 / 3.0) < 0.02);
  // Each state masks one arm: arms 0 and 3 are valid in one state each (half the steps, a
  // third of those: 1/6), arms 1 and 2 in both (1/3). sd of a share about 0.006: 0.03 is 5.
  CHECK(std::abs(count[0] / double(n) - 1.0 / 6.0) < 0.03);
  CHECK(std::abs(count[3] / double(n) - 1.0 / 6.0) < 0.03);
  CHECK(std::abs(count[1] / double(n) - 1.0 / 3.0) < 0.03);
  CHECK(std::abs(count[2] / double(n) - 1.0 / 3.0) < 0.03);
}

namespace {
/// Checks each stored log-prob against log((1 - e) pi + e u), computed here, with e the
/// schedule's at that step (`e_at`, written out by the caller).
template <class EAt>
void check_mixture(const KeepingSink& s, UniformExploration explore, EAt e_at) {
  const double e0 = explore.final_e > 0 ? explore.final_e : explore.initial_e;
  // The acting policy never changes here (no learner): its density at each action, from a copy
  // made the same way, under the state's mask.
  MaskedArms env;
  PolicyNetwork<MaskedArms::action_space> policy(space_shape<MaskedArms::action_space>(env.spec()), 2,
                                                 arms_config().policy);
  Actor<MaskedArms> fresh(env.spec(), arms_config().policy, 21, e0);
  policy.params().value = fresh.policy().params().value;
  policy.set_training(false);
  HybridDistribution<MaskedArms::action_space> d;
  d.set_shape(policy.shape());
  ActionBatch<MaskedArms::action_space> b;
  b.set_shape(policy.shape());
  b.resize(1);
  RowVectorX lp;
  int beyond = 0, mixed = 0;
  for (std::size_t i = 0; i < s.actions.size(); ++i) {
    MatrixX o = s.observations[i];
    policy.forward(o, d);
    d.mask(s.masks[i]);
    b.set(0, s.actions[i]);
    d.log_prob(b, 1, lp);
    const double pi = std::exp(static_cast<double>(lp(0)));
    const double c = s.actions[i].continuous(0);
    // u: 1/2 per unit of the command in [-1, 1], 1/3 per valid arm (each state masks one of 4).
    const bool inside = c >= -1.0 && c <= 1.0;
    const double u = inside ? 0.5 / 3.0 : 0.0;
    beyond += !inside;
    mixed += inside;
    const double e = e_at(static_cast<double>(i));
    const double want = std::log((1 - e) * pi + e * u);
    CHECK(s.logps[i] == Approx(want).epsilon(1e-4));
  }
  CHECK(mixed > 300);  // most draws are inside the bounds; a policy sample beyond them has u = 0
  INFO("beyond the bounds: " << beyond);
}
}  // namespace

TEST_CASE("Uniform exploration: the stored behaviour log-prob is the mixture's, computed independently",
          "[masks][exploration]") {
  const KeepingSink s = explore_arms(0.4, 400);
  check_mixture(s, 0.4, [](double) { return 0.4; });
}

TEST_CASE("Uniform exploration's schedule: linear from the initial probability to the final one, then constant",
          "[masks][exploration]") {
  const UniformExploration sch(0.1, 1.0, 1000);
  CHECK(sch.at(0) == 1.0);
  CHECK(sch.at(250) == Approx(0.775));
  CHECK(sch.at(500) == Approx(0.55));
  CHECK(sch.at(999) == Approx(0.1009));
  CHECK(sch.at(1000) == 0.1);
  CHECK(sch.at(100000) == 0.1);
  CHECK(UniformExploration(0.2).at(0) == 0.2);
  CHECK(UniformExploration(0.2, 1.0, 0).at(0) == 0.2);  // no steps: no schedule
  CHECK_FALSE(UniformExploration(0.0, 0.5, 0).any());
  CHECK(UniformExploration(0.0, 0.5, 10).any());
  // The actor uses the step it is given: from 1 (the uniform density alone) down to 0 over
  // 400 steps, each stored log-prob the mixture's at that step's e = 1 - t / 400 ...
  const KeepingSink s = explore_arms(UniformExploration(0.0, 1.0, 400), 400);
  check_mixture(s, UniformExploration(0.0, 1.0, 400), [](double t) { return 1.0 - t / 400.0; });
  // ... and the draws follow it: with a narrow policy (std 0.05 about its mean), the first 100
  // steps (e from 1 to 0.5, three quarters uniform) spread the command over [-1, 1] (uniform:
  // variance 1/3, so about 0.25 here), the steps after the schedule's end are the policy's.
  MaskedArms env;
  PolicyConfig narrow = arms_config().policy;
  narrow.init_std = 0.05;
  Actor<MaskedArms> actor(env.spec(), narrow, 21, UniformExploration(0.0, 1.0, 200));
  Rng init_rng(3);
  actor.policy().init(init_rng);  // an Actor's own network starts at zero (the learner's is copied in)
  KeepingSink late;
  std::int64_t n = 0;
  for (int i = 0; i < 1200; ++i) actor.step(env, late, n, false);
  auto variance = [&](std::size_t from, std::size_t to) {
    double m = 0, q = 0;
    for (std::size_t i = from; i < to; ++i) m += late.actions[i].continuous(0);
    m /= static_cast<double>(to - from);
    for (std::size_t i = from; i < to; ++i) q += std::pow(late.actions[i].continuous(0) - m, 2);
    return q / static_cast<double>(to - from);
  };
  const double v_early = variance(0, 100), v_after = variance(200, 1200);
  INFO("variance of the command: first 100 steps " << v_early << ", steps 200-1200 " << v_after);
  CHECK(v_early > 0.15);
  CHECK(v_after < 0.01);  // 0.05^2 = 0.0025
}

TEST_CASE("Uniform exploration: a value outside [0, 1) or infinite action bounds are refused, naming them",
          "[masks][exploration]") {
  AgentConfig c = arms_config();
  c.uniform_exploration = 1.0;
  CHECK_THROWS_WITH(c.validate(), Contains("AgentConfig.uniform_exploration = 1 is invalid; allowed: [0, 1)"));
  c.uniform_exploration = -0.1;
  CHECK_THROWS_AS(c.validate(), ConfigError);
  c.uniform_exploration = 0.0;
  c.uniform_exploration_initial = 1.5;
  CHECK_THROWS_WITH(c.validate(),
                    Contains("AgentConfig.uniform_exploration_initial = 1.5 is invalid; allowed: [0, 1]"));
  c.uniform_exploration_initial = 1.0;
  CHECK_NOTHROW(c.validate());
  c.uniform_exploration_steps = -1;
  CHECK_THROWS_WITH(c.validate(), Contains("AgentConfig.uniform_exploration_steps = -1 is invalid; allowed: >= 0"));
  MaskedArms env;
  EnvSpec spec = env.spec();
  spec.action_high(0) = std::numeric_limits<float>::infinity();
  CHECK_THROWS_WITH((Actor<MaskedArms>(spec, c.policy, 1, 0.1)),
                    Contains("uniform_exploration is 0.1") && Contains("dimension 0 has the bounds [-1, inf]"));
  CHECK_NOTHROW((Actor<MaskedArms>(spec, c.policy, 1, 0.0)));
  CHECK_THROWS_WITH((Actor<MaskedArms>(spec, c.policy, 1, UniformExploration(0.0, 0.5, 100))),
                    Contains("uniform_exploration is 0.5"));
}

TEST_CASE("Uniform exploration's schedule: a checkpoint resumes it bit for bit, and a version-5 file has none",
          "[masks][exploration]") {
  AgentConfig c = arms_config();
  c.uniform_exploration = 0.05;
  c.uniform_exploration_initial = 1.0;
  c.uniform_exploration_steps = 600;
  MaskedArms ea, eb;
  Agent<MaskedArms> a(ea.spec(), c, 5, toy::quiet());
  a.train(ea, 300);  // saved in the middle of the schedule
  const fs::path dir = testfiles::temp_dir("explore_schedule");
  a.save((dir / "a.hympo").string());
  Agent<MaskedArms> b = Agent<MaskedArms>::load((dir / "a.hympo").string(), toy::quiet());
  CHECK(b.config().uniform_exploration_initial == 1.0);
  CHECK(b.config().uniform_exploration_steps == 600);
  eb = ea;
  a.train(ea, 500);
  b.train(eb, 500);
  CHECK(a.core().learner.policy().params().value == b.core().learner.policy().params().value);
  // The schedule is used: with the same final probability and none, the seed acts otherwise.
  c.uniform_exploration_steps = 0;
  MaskedArms ez;
  Agent<MaskedArms> z(ez.spec(), c, 5, toy::quiet());
  z.train(ez, 800);
  CHECK(z.core().learner.policy().params().value != a.core().learner.policy().params().value);
  fs::remove_all(dir);
  // A version-5 configuration (written without the schedule's fields) reads with no schedule.
  AgentConfig with = arms_config();
  with.uniform_exploration = 0.3;
  with.uniform_exploration_initial = 0.9;
  with.uniform_exploration_steps = 77;
  io::Writer w;
  visit_fields(with, [&](const std::string& name, const auto& x) {
    if (config_field_since(name) > 5u) return;
    w.str(name);
    io::detail::put_value(w, x);
  });
  const std::string bytes = w.data();
  io::Reader r(bytes, "a version-5 configuration");
  const AgentConfig got = io::get_config(r, 5u);
  CHECK(got.uniform_exploration == 0.3);
  CHECK(got.uniform_exploration_initial == 0.0);
  CHECK(got.uniform_exploration_steps == 0);
  io::Reader r6(bytes, "the same bytes read as version 6");
  CHECK_THROWS_AS(io::get_config(r6, 6u), std::exception);  // the fields it expects are missing
}

TEST_CASE("Uniform exploration: a checkpoint keeps the setting and resumes bit for bit", "[masks][exploration]") {
  AgentConfig c = arms_config();
  c.uniform_exploration = 0.25;
  MaskedArms ea, eb;
  Agent<MaskedArms> a(ea.spec(), c, 5, toy::quiet());
  a.train(ea, 400);
  const fs::path dir = testfiles::temp_dir("explore");
  a.save((dir / "a.hympo").string());
  Agent<MaskedArms> b = Agent<MaskedArms>::load((dir / "a.hympo").string(), toy::quiet());
  CHECK(b.config().uniform_exploration == 0.25);
  eb = ea;
  a.train(ea, 300);
  b.train(eb, 300);
  CHECK(a.core().learner.policy().params().value == b.core().learner.policy().params().value);
  // And the setting is used: without it the same seed acts otherwise.
  c.uniform_exploration = 0.0;
  MaskedArms ez;
  Agent<MaskedArms> z(ez.spec(), c, 5, toy::quiet());
  z.train(ez, 700);
  CHECK(z.core().learner.policy().params().value != a.core().learner.policy().params().value);
  fs::remove_all(dir);
}
