// SPDX-License-Identifier: Apache-2.0
// DynamicSpace, the run-time-sized action space: its shape's checks, and the same bits as the
// compile-time space of the same shape through the distribution, the replay and whole learner
// steps (sampled and exact E-step, the fused and the GEMM first critic layer, many categorical
// dimensions), from the same seed.
#include <catch2/catch.hpp>

#include <hympo/agent/agent.hpp>
#include <hympo/io/policy.hpp>
#include <hympo/mpo/learner.hpp>
#include <hympo/mpo/synthetic.hpp>

#include <string>
#include <vector>

#include "files.hpp"
#include "toy_envs.hpp"

using namespace hympo;

namespace {
template <class Space>
std::vector<int> choices_of() {
  return std::vector<int>(Space::choices.begin(), Space::choices.end());
}

SpaceSpec spec_for(int continuous, Index obs = 5) {
  SpaceSpec s;
  s.name = "bits";
  s.observation_dims = obs;
  s.action_low = VectorX::LinSpaced(continuous, -1.0f, -0.5f);
  s.action_high = VectorX::LinSpaced(continuous, 0.5f, 1.5f);
  return s;
}

template <class A, class B>
bool same_bits(const A& a, const B& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && (a.array() == b.array()).all();
}

// Steps a compile-time and a run-time learner of the same shape on the same synthetic batches
// and requires every parameter, dual and statistic to be the same bits after each step.
template <class Static>
void check_learners(MpoConfig mpo, int steps = 4) {
  const SpaceSpec spec = spec_for(Static::continuous_dims);
  SpaceSpec dspec = spec;
  dspec.action_choices = choices_of<Static>();
  const PolicyConfig pc{.hidden = {16, 12}};
  const QConfig qc{.hidden = {24, 20}};
  mpo.target_update_period = 2;
  Learner<Static> a(spec, mpo, pc, qc, 7);
  Learner<DynamicSpace> b(dspec, mpo, pc, qc, 7);
  REQUIRE(b.shape() == SpaceShape::of<Static>());
  REQUIRE(b.joint_choices() == a.joint_choices());
  REQUIRE(same_bits(a.policy().params().value, b.policy().params().value));
  REQUIRE(same_bits(a.critic().params().value, b.critic().params().value));
  SequenceBatch<Static> sa;
  SequenceBatch<DynamicSpace> sb;
  for (int i = 0; i < steps; ++i) {
    mpo::fill_synthetic_batch(spec, 6, 3, 100 + static_cast<std::uint64_t>(i), sa);
    mpo::fill_synthetic_batch(dspec, 6, 3, 100 + static_cast<std::uint64_t>(i), sb);
    if (i == 2) {  // a padded batch: the masks' paths too
      sa.mask(5) = sb.mask(5) = 0;
      sa.mask(11) = sb.mask(11) = 0;
    }
    const UpdateStats x = a.step(sa), y = b.step(sb);
    INFO("step " << i);
    CHECK(x.critic_loss == y.critic_loss);
    CHECK(x.temperature == y.temperature);
    CHECK(x.kl_q_rel == y.kl_q_rel);
    CHECK(x.kl_mean_rel == y.kl_mean_rel);
    CHECK(x.kl_std_rel == y.kl_std_rel);
    CHECK(x.kl_discrete_rel == y.kl_discrete_rel);
    CHECK(x.q_mean == y.q_mean);
    REQUIRE(same_bits(a.policy().params().value, b.policy().params().value));
    REQUIRE(same_bits(a.critic().params().value, b.critic().params().value));
    REQUIRE(same_bits(a.duals_raw(), b.duals_raw()));
  }
}
// toy::PointMass with its action space given at run time: the same dynamics, rewards and spec.
struct DynamicPointMass : toy::PointMass {
  using action_space = DynamicSpace;
  EnvSpec spec() const {
    EnvSpec s = toy::PointMass::spec();
    s.action_choices = {2};
    return s;
  }
  TimeStep step(const Action<DynamicSpace>& a) {
    Action<toy::PointMass::action_space> b;
    b.continuous(0) = a.continuous(0);
    b.discrete[0] = a.discrete[0];
    return toy::PointMass::step(b);
  }
};
}  // namespace

TEST_CASE("SpaceShape: sizes, offsets and signature as the compile-time space spells them") {
  using Space = HybridSpace<Continuous<2>, Categorical<3>, Categorical<2>>;
  const SpaceShape s = SpaceShape::of<Space>();
  CHECK(s.continuous() == 2);
  CHECK(s.discrete() == 2);
  CHECK(s.logits() == 5);
  CHECK(s.offset(0) == 0);
  CHECK(s.offset(1) == 3);
  CHECK(s.joint_choices() == 6);
  CHECK(s.signature() == space_signature<Space>());
  CHECK(s == SpaceShape(2, {3, 2}));
  CHECK_FALSE(s == SpaceShape(2, {2, 3}));
  CHECK(SpaceShape(0, {2, 2, 2, 2, 2, 2, 2, 2, 2, 2}).joint_choices() == 1024);
  CHECK(SpaceShape(3, {}).signature() == "c3;d");
}

TEST_CASE("SpaceShape: an invalid shape is refused, naming what is wrong") {
  CHECK_THROWS_WITH(SpaceShape(1, {3, 1}), Catch::Contains("choices[1] = 1") && Catch::Contains("one choice"));
  CHECK_THROWS_WITH(SpaceShape(0, {}), Catch::Contains("no dimension"));
  CHECK_THROWS_WITH(SpaceShape(-2, {2}), Catch::Contains("continuous = -2"));
  // A spec's choices: given for a compile-time space, they must be its own.
  SpaceSpec spec = spec_for(2);
  spec.action_choices = {3, 3};
  CHECK_THROWS_WITH((space_shape<HybridSpace<Continuous<2>, Categorical<3>, Categorical<2>>>(spec)),
                    Catch::Contains("action_choices = {3,3}") && Catch::Contains("c2;d3,2"));
  spec.action_choices = {3, 1};
  CHECK_THROWS_WITH(space_shape<DynamicSpace>(spec),
                    Catch::Contains("bits: EnvSpec.action_choices") && Catch::Contains("choices[1] = 1"));
  // A learner refuses a DynamicSpace spec without dimensions.
  SpaceSpec none = spec_for(0);
  CHECK_THROWS_AS(Learner<DynamicSpace>(none, MpoConfig{}, PolicyConfig{}, QConfig{}, 1), ConfigError);
  // An unshaped run-time batch cannot be sized.
  ActionBatch<DynamicSpace> unshaped;
  CHECK_THROWS_WITH(unshaped.resize(3), Catch::Contains("set_shape"));
}

TEST_CASE("DynamicSpace: the distribution samples, scores and takes the mode as the compile-time space does") {
  using Space = HybridSpace<Continuous<3>, Categorical<4>, Categorical<2>>;
  const SpaceShape shape = SpaceShape::of<Space>();
  HybridDistribution<Space> a(4);
  HybridDistribution<DynamicSpace> b(shape, 4);
  Rng init(3);
  for (Index i = 0; i < a.mean.size(); ++i) a.mean.data()[i] = static_cast<float>(init.normal());
  for (Index i = 0; i < a.std_raw.size(); ++i) a.std_raw.data()[i] = static_cast<float>(init.normal());
  for (Index i = 0; i < a.logits.size(); ++i) a.logits.data()[i] = static_cast<float>(init.normal());
  b.mean = a.mean;
  b.std_raw = a.std_raw;
  b.logits = a.logits;
  a.update();
  b.update();
  Rng ra(11), rb(11);
  ActionBatch<Space> xa;
  ActionBatch<DynamicSpace> xb(shape, 0);
  a.sample(ra, 50, xa);
  b.sample(rb, 50, xb);
  CHECK(same_bits(xa.continuous, xb.continuous));
  CHECK(same_bits(xa.discrete, xb.discrete));
  RowVectorX la, lb;
  a.log_prob(xa, 50, la);
  b.log_prob(xb, 50, lb);
  CHECK(same_bits(la, lb));
  a.mode(xa);
  b.mode(xb);
  CHECK(same_bits(xa.discrete, xb.discrete));
  // One action out and back.
  Action<DynamicSpace> one(shape);
  xb.get(2, one);
  CHECK(one.continuous.size() == 3);
  CHECK(one.discrete.size() == 2);
  CHECK(one.discrete[0] == xa.discrete(0, 2));
  Action<DynamicSpace> wrong(SpaceShape(1, {2}));
  CHECK_THROWS_AS(xb.set(0, wrong), DimensionError);
}

TEST_CASE("DynamicSpace: the replay stores and samples the same sequences as the compile-time space's") {
  using Space = HybridSpace<Continuous<2>, Categorical<3>>;
  const SpaceShape shape = SpaceShape::of<Space>();
  SequenceReplay<Space> ra(2, 64, 4);
  SequenceReplay<DynamicSpace> rb(shape, 2, 64, 4);
  Rng data(5);
  for (int e = 0; e < 5; ++e) {
    VectorX o(2);
    o << static_cast<float>(e), 0.5f;
    ra.begin_episode(o);
    rb.begin_episode(o);
    for (int t = 0; t < 3 + e; ++t) {
      Action<Space> a;
      a.continuous << static_cast<float>(data.normal()), static_cast<float>(data.normal());
      a.discrete[0] = static_cast<int>(data.uniform_int(3));
      Action<DynamicSpace> b(shape);
      b.continuous = a.continuous;
      b.discrete[0] = a.discrete[0];
      o(1) += 1;
      ra.add(a, 0.25 * t, 0.99, -1.5, o);
      rb.add(b, 0.25 * t, 0.99, -1.5, o);
    }
    ra.end_episode();
    rb.end_episode();
  }
  REQUIRE(ra.sequences() == rb.sequences());
  SequenceBatch<Space> ba;
  SequenceBatch<DynamicSpace> bb;
  Rng sa(9), sb(9);
  ra.sample(sa, 8, ba);
  rb.sample(sb, 8, bb);
  CHECK(same_bits(ba.observations, bb.observations));
  CHECK(same_bits(ba.actions.continuous, bb.actions.continuous));
  CHECK(same_bits(ba.actions.discrete, bb.actions.discrete));
  CHECK(same_bits(ba.mask, bb.mask));
  // An action of another shape is refused.
  Action<DynamicSpace> wrong(SpaceShape(3, {3}));
  rb.begin_episode(VectorX::Zero(2));
  CHECK_THROWS_AS(rb.add(wrong, 0, 1, 0, VectorX::Zero(2)), DimensionError);
}

TEST_CASE("DynamicSpace: learner steps give the compile-time space's bits (hybrid, sampled E-step)") {
  MpoConfig mpo;
  mpo.exact_discrete_limit = 0;
  mpo.action_samples = 5;
  check_learners<HybridSpace<Continuous<2>, Categorical<3>, Categorical<2>>>(mpo);
}

TEST_CASE("DynamicSpace: learner steps give the compile-time space's bits (exact E-step, action penalty)") {
  MpoConfig mpo;
  mpo.exact_discrete_limit = 8;
  mpo.action_samples = 4;
  mpo.action_penalty = true;
  check_learners<HybridSpace<Continuous<1>, Categorical<3>, Categorical<2>>>(mpo);
}

TEST_CASE("DynamicSpace: learner steps give the compile-time space's bits (6 continuous dims: the GEMM layer)") {
  MpoConfig mpo;
  mpo.action_samples = 3;
  mpo.per_dim_constraints = true;
  check_learners<Continuous<6>>(mpo);
  check_learners<HybridSpace<Continuous<6>, Categorical<2>>>(mpo);
}

TEST_CASE("DynamicSpace: learner steps give the compile-time space's bits (Hard Move(10): 10 two-way choices)") {
  using HardMove10 =
      HybridSpace<Continuous<1>, Categorical<2>, Categorical<2>, Categorical<2>, Categorical<2>, Categorical<2>,
                  Categorical<2>, Categorical<2>, Categorical<2>, Categorical<2>, Categorical<2>>;
  MpoConfig mpo;
  mpo.action_samples = 4;
  check_learners<HardMove10>(mpo, 3);
  check_learners<Categorical<5>>(mpo, 3);
}

TEST_CASE("DynamicSpace: an Agent trains, evaluates, checkpoints and exports as the compile-time space's does") {
  const auto dir = testfiles::temp_dir("dynamic_space");
  AgentConfig cfg = toy::tiny_config(16, 16, 100, 4000);
  toy::PointMass se;
  DynamicPointMass de;
  Agent<toy::PointMass> sa(se.spec(), cfg, 4, toy::quiet());
  Agent<DynamicPointMass> da(de.spec(), cfg, 4, toy::quiet());
  const TrainResult rs = sa.train(se, 600), rd = da.train(de, 600);
  CHECK(rs.learner_steps == rd.learner_steps);
  CHECK(rs.learner_steps > 100);
  REQUIRE(same_bits(sa.learner().policy().params().value, da.learner().policy().params().value));
  REQUIRE(same_bits(sa.learner().critic().params().value, da.learner().critic().params().value));
  CHECK(sa.evaluate(se, 3) == da.evaluate(de, 3));
  VectorX obs(2);
  obs << 0.3f, -0.1f;
  const auto a1 = sa.act(obs);
  const auto a2 = da.act(obs);
  CHECK(a1.continuous(0) == a2.continuous(0));
  CHECK(a1.discrete[0] == a2.discrete[0]);
  // With a mask that leaves only the other gear, both pick it.
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 1> only(2);
  only << (a1.discrete[0] == 0 ? 0 : 1), (a1.discrete[0] == 0 ? 1 : 0);
  CHECK(sa.act(obs, only).discrete[0] == 1 - a1.discrete[0]);
  CHECK(da.act(obs, only).discrete[0] == 1 - a1.discrete[0]);

  // A checkpoint resumes exactly: the loaded agent and the one that went on agree bit for bit.
  const std::string ck = (dir / "dyn.ckpt").string();
  da.save(ck);
  Agent<DynamicPointMass> back = Agent<DynamicPointMass>::load(ck, toy::quiet());
  CHECK(back.learner().shape() == SpaceShape(1, {2}));
  DynamicPointMass de2;
  da.train(de, 200);
  back.train(de2, 200);
  CHECK(same_bits(da.learner().policy().params().value, back.learner().policy().params().value));
  // ... and a compile-time agent refuses it, naming both spaces.
  CHECK_THROWS_WITH(Agent<toy::Faulty>::load(ck), Catch::Contains("c1;d2") && Catch::Contains("c1;d"));

  // Policy files: a run-time runner reads its own and a compile-time agent's, with the same actions.
  const std::string pd = (dir / "dyn.policy").string(), ps = (dir / "static.policy").string();
  da.export_policy(pd);
  sa.train(se, 200);
  sa.export_policy(ps);
  auto rdyn = PolicyRunner<DynamicSpace>::load(pd);
  auto rfrom_static = PolicyRunner<DynamicSpace>::load(ps);
  auto rstatic = PolicyRunner<toy::PointMass::action_space>::load(ps);
  CHECK(rdyn.shape() == SpaceShape(1, {2}));
  const auto x = rfrom_static.act(obs);
  const auto y = rstatic.act(obs);
  CHECK(x.continuous(0) == y.continuous(0));
  CHECK(x.discrete[0] == y.discrete[0]);
  CHECK(rdyn.act(obs).discrete[0] == da.act(obs).discrete[0]);
  // A compile-time runner refuses a file of another shape.
  CHECK_THROWS_WITH((PolicyRunner<HybridSpace<Continuous<1>, Categorical<3>>>::load(pd)), Catch::Contains("c1;d2"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("DynamicSpace: the threaded loop trains a run-time space as it does the compile-time one") {
  // Threaded mode's actor thread acts on its own copy of the policy (a DynamicSpace network and
  // distribution sized at construction); the learner steps beside it. The two runs differ in
  // their interleaving, so the check is that both train and that the actions stay in the space.
  AgentConfig cfg = toy::tiny_config(16, 16, 100, 4000);
  DynamicPointMass de;
  Agent<DynamicPointMass> da(de.spec(), cfg, 6, toy::quiet(true));
  const TrainResult r = da.train(de, 800);
  CHECK(r.env_steps == 800);
  CHECK(r.learner_steps > 0);
  VectorX obs(2);
  obs << -0.2f, 0.4f;
  const Action<DynamicSpace> a = da.act(obs);
  CHECK(a.continuous.size() == 1);
  REQUIRE(a.discrete.size() == 1);
  CHECK((a.discrete[0] == 0 || a.discrete[0] == 1));
  CHECK(std::isfinite(da.evaluate(de, 2)));
}
