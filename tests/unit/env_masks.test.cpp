// SPDX-License-Identifier: Apache-2.0
// Action masks from the environment (TimeStep::action_mask) through the whole agent: the
// actor samples among the valid choices, replay stores each observation's mask and samples it
// in the observations' layout (padding repeats the last one), checkpoints carry it (format 4;
// a version-3 file still loads), the MPI chunk carries it, evaluation takes the mode among the
// valid choices, and a bad mask is an EnvironmentError naming the step and the dimension. An
// agent on a bandit whose best arm is masked in one state never chooses a masked arm, in
// training (single and threaded loop) or evaluation, and learns the best valid arm.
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
  // Saved again it is a version-4 file that loads to the same state: both continue alike.
  const fs::path dir = testfiles::temp_dir("v3");
  a.save((dir / "v4.hympo").string());
  Agent<toy::PointMass> b = Agent<toy::PointMass>::load((dir / "v4.hympo").string(), toy::quiet());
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
