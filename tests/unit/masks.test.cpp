// SPDX-License-Identifier: Apache-2.0
// Action masks (per-state invalid categorical choices) in the distribution and the learner:
// a masked choice is never sampled (10^5 draws) nor the mode, the valid ones keep their
// renormalised probabilities, the KL and the entropy are the closed forms over the valid
// choices, a dimension with every choice masked is an error naming it, and a bandit whose best
// arm is masked in one of two states learns the best valid arm there (sampled and exact E-step).
#include <catch2/catch.hpp>

#include <hympo/io/policy.hpp>
#include <hympo/mpo/learner.hpp>

#include <cmath>
#include <vector>

using namespace hympo;

namespace {
using Space = HybridSpace<Continuous<1>, Categorical<4>, Categorical<3>>;

HybridDistribution<Space> three_states() {
  HybridDistribution<Space> d(3);
  d.mean.setZero();
  d.std_raw.setZero();
  // Dimension 0's logits favour choice 0 (the one masked below), dimension 1's choice 2.
  for (Index b = 0; b < 3; ++b) {
    d.logits.col(b) << 2.0f, 0.5f, -0.3f, 0.1f, -1.0f, 0.0f, 1.5f;
  }
  d.update();
  return d;
}

ActionMask mask_for_three() {
  ActionMask m = ActionMask::Ones(7, 3);
  m(0, 1) = 0;            // state 1: dimension 0's choice 0
  m(0, 2) = m(2, 2) = 0;  // state 2: choices 0 and 2 of dimension 0 ...
  m(6, 2) = 0;            // ... and choice 2 of dimension 1
  return m;
}
}  // namespace

TEST_CASE("Masks: a masked choice is never sampled nor the mode, and the valid ones keep their odds", "[masks]") {
  HybridDistribution<Space> d = three_states();
  const MatrixX logits = d.logits;
  const ActionMask m = mask_for_three();
  d.mask(m);
  const int n = 100000;
  ActionBatch<Space> a;
  Rng rng(17);
  d.sample(rng, n, a);
  for (Index b = 0; b < 3; ++b) {
    std::vector<int> count(7, 0);
    for (int k = 0; k < n; ++k) {
      ++count[static_cast<std::size_t>(a.discrete(0, b * n + k))];
      ++count[static_cast<std::size_t>(4 + a.discrete(1, b * n + k))];
    }
    for (int i = 0; i < 7; ++i) {
      INFO("state " << b << " logit " << i);
      if (m(i, b) == 0) {
        CHECK(count[static_cast<std::size_t>(i)] == 0);
        continue;
      }
      // The renormalised softmax over the valid choices of the logit's dimension.
      const int lo = i < 4 ? 0 : 4, hi = i < 4 ? 4 : 7;
      double z = 0;
      for (int q = lo; q < hi; ++q)
        if (m(q, b)) z += std::exp(static_cast<double>(logits(q, b)));
      const double p = std::exp(static_cast<double>(logits(i, b))) / z;
      CHECK(std::exp(static_cast<double>(d.log_probs(i, b))) == Approx(p).epsilon(1e-5));
      // Binomial: 4.5 standard deviations (a false alarm about once in 10^5 checks).
      CHECK(std::abs(count[static_cast<std::size_t>(i)] - n * p) <= 4.5 * std::sqrt(n * p * (1 - p)) + 1);
    }
  }
  // The mode: choice 0 has the largest logit, but it is masked in states 1 and 2.
  d.mode(a);
  CHECK(a.discrete(0, 0) == 0);
  CHECK(a.discrete(0, 1) == 1);
  CHECK(a.discrete(0, 2) == 1);
  CHECK(a.discrete(1, 2) == 1);  // choice 2 is the largest of dimension 1, masked in state 2
  CHECK(a.discrete(1, 1) == 2);
}

TEST_CASE("Masks: KL and entropy over the valid choices, finite and in closed form", "[masks]") {
  HybridDistribution<Space> old = three_states(), cur = three_states();
  cur.logits.row(1).array() += 0.7f;  // dimension 0's choice 1 more likely
  cur.logits.row(5).array() -= 0.4f;
  cur.update();
  const ActionMask m = mask_for_three();
  old.mask(m);
  cur.mask(m);
  MatrixX kl;
  kl_categorical(old, cur, kl);
  RowVectorX h;
  cur.entropy(h);
  for (Index b = 0; b < 3; ++b) {
    double want_h = 0.5 * std::log(2 * 3.14159265358979323846 * std::exp(1.0)) *
                    static_cast<double>(cur.std(0, b) > 0 ? 1 : 0);  // the Gaussian's part, sigma = softplus(0)
    want_h += std::log(static_cast<double>(cur.std(0, b)));
    for (int dim = 0; dim < 2; ++dim) {
      const int lo = dim == 0 ? 0 : 4, hi = dim == 0 ? 4 : 7;
      double zo = 0, zc = 0;
      for (int q = lo; q < hi; ++q)
        if (m(q, b)) {
          zo += std::exp(static_cast<double>(old.logits(q, b)));
          zc += std::exp(static_cast<double>(cur.logits(q, b)));
        }
      double k = 0;
      for (int q = lo; q < hi; ++q)
        if (m(q, b)) {
          const double po = std::exp(static_cast<double>(old.logits(q, b))) / zo;
          const double pc = std::exp(static_cast<double>(cur.logits(q, b))) / zc;
          k += po * std::log(po / pc);
          want_h -= pc * std::log(pc);
        }
      INFO("state " << b << " dimension " << dim);
      REQUIRE(std::isfinite(kl(dim, b)));
      CHECK(kl(dim, b) == Approx(k).margin(1e-6));
    }
    REQUIRE(std::isfinite(h(b)));
    CHECK(h(b) == Approx(want_h).margin(1e-5));
  }
}

TEST_CASE("Masks: a dimension with every choice masked is an error naming it, and so is a mask of another size",
          "[masks]") {
  HybridDistribution<Space> d = three_states();
  ActionMask m = ActionMask::Ones(7, 3);
  m.block(4, 2, 3, 1).setZero();
  CHECK_THROWS_WITH(d.mask(m, "the acting policy"), Catch::Contains("the acting policy") &&
                                                        Catch::Contains("categorical dimension 1") &&
                                                        Catch::Contains("state 2"));
  CHECK_THROWS_AS(d.mask(ActionMask::Ones(6, 3)), DimensionError);
  CHECK_NOTHROW(d.mask(ActionMask()));  // empty: nothing masked
}

namespace {
// A two-state discrete bandit (observation 0 or 1): arm rewards 1.0 / 0.2 / 0.5 / 0.8, with
// arm 0, the best, masked in state 1; the best valid arm there is 3.
struct MaskedBandit {
  using BSpace = HybridSpace<Categorical<4>>;
  Learner<BSpace> learner;
  Rng rng{5};
  SequenceBatch<BSpace> batch;
  HybridDistribution<BSpace> pi;
  ActionBatch<BSpace> a;
  RowVectorX lp;
  static SpaceSpec spec() {
    SpaceSpec s;
    s.name = "masked-bandit";
    s.observation_dims = 1;
    return s;
  }
  static MpoConfig mpo(int exact_limit) {
    MpoConfig m;
    m.discount = 0.0;
    m.epsilon_discrete = 1e-2;
    m.target_update_period = 5;
    m.policy_optimizer.learning_rate = 1e-3;
    m.critic_optimizer.learning_rate = 3e-3;
    m.exact_discrete_limit = exact_limit;
    return m;
  }
  explicit MaskedBandit(int exact_limit)
      : learner(spec(), mpo(exact_limit), PolicyConfig{.hidden = {32, 32}}, QConfig{.hidden = {64, 64}}, 11) {}
  static ActionMask masks(const MatrixX& obs) {
    ActionMask m = ActionMask::Ones(4, obs.cols());
    for (Index c = 0; c < obs.cols(); ++c)
      if (obs(0, c) > 0.5f) m(0, c) = 0;
    return m;
  }
  int emitted_masked = 0;
  UpdateStats step(Index B = 64) {
    const double r[4] = {1.0, 0.2, 0.5, 0.8};
    batch.resize(1, B, 1);
    for (Index c = 0; c < batch.observations.cols(); ++c)
      batch.observations(0, c) = static_cast<float>(rng.uniform_int(2));
    batch.action_masks = masks(batch.observations);
    const MatrixX obs = batch.observations.leftCols(B);
    learner.policy().forward(obs, pi);  // behaviour = the current policy, masked
    pi.mask(batch.action_masks.leftCols(B));
    pi.sample(rng, 1, a);
    pi.log_prob(a, 1, lp);
    batch.actions = a;
    for (Index i = 0; i < B; ++i) {
      if (batch.action_masks(a.discrete(0, i), i) == 0) ++emitted_masked;
      batch.rewards(i) = static_cast<float>(r[a.discrete(0, i)]);
      batch.discounts(i) = 0.0f;
      batch.behaviour_log_probs(i) = lp(i);
    }
    return learner.step(batch);
  }
};
}  // namespace

TEST_CASE("Masks: a bandit whose best arm is masked in one state learns the best valid arm there", "[masks][bandit]") {
  for (int exact : {0, 4}) {  // the sampled E-step, then the exact one over the 4 choices
    INFO("exact_discrete_limit " << exact);
    MaskedBandit b(exact);
    for (int i = 0; i < 300; ++i) {
      const UpdateStats s = b.step();
      REQUIRE(std::isfinite(s.critic_loss));
      REQUIRE(std::isfinite(s.kl_discrete_rel));
      REQUIRE(std::isfinite(s.temperature));
    }
    CHECK(b.emitted_masked == 0);
    MatrixX obs(1, 2);
    obs << 0.0f, 1.0f;
    b.learner.policy().forward(obs, b.pi);
    b.pi.mask(MaskedBandit::masks(obs));
    ActionBatch<MaskedBandit::BSpace> mode;
    b.pi.mode(mode);
    CHECK(mode.discrete(0, 0) == 0);  // state 0: the best arm
    CHECK(mode.discrete(0, 1) == 3);  // state 1: arm 0 masked, the best valid arm
    CHECK(std::exp(b.pi.log_probs(0, 0)) > 0.8);
    CHECK(std::exp(b.pi.log_probs(3, 1)) > 0.8);
  }
}

TEST_CASE("Masks: the learner's policy gradient never reaches a masked choice's logit", "[masks][learner]") {
  // Arm 0 masked in every state: its logit's head row and bias get exactly zero gradient at every
  // step (the target policy's samples never hold it, and the online policy's KL and likelihood
  // terms leave it out); unmasked, the same steps give it a gradient.
  for (int exact : {0, 4}) {
    for (bool use_mask : {true, false}) {
      INFO("exact_discrete_limit " << exact << ", masked " << use_mask);
      MaskedBandit b(exact);
      double largest = 0;
      for (int i = 0; i < 20; ++i) {
        const Index B = 32;
        b.batch.resize(1, B, 1);
        for (Index c = 0; c < b.batch.observations.cols(); ++c)
          b.batch.observations(0, c) = static_cast<float>(b.rng.uniform_int(2));
        ActionMask m = ActionMask::Ones(4, b.batch.observations.cols());
        m.row(0).setZero();
        b.batch.action_masks = use_mask ? m : ActionMask();
        const MatrixX obs = b.batch.observations.leftCols(B);
        b.learner.policy().forward(obs, b.pi);
        b.pi.mask(m.leftCols(B));  // the behaviour never picks arm 0 either way
        b.pi.sample(b.rng, 1, b.a);
        b.pi.log_prob(b.a, 1, b.lp);
        b.batch.actions = b.a;
        for (Index k = 0; k < B; ++k) {
          b.batch.rewards(k) = static_cast<float>(0.25 * b.a.discrete(0, k));
          b.batch.discounts(k) = 0.0f;
          b.batch.behaviour_log_probs(k) = b.lp(k);
        }
        const UpdateStats s = b.learner.step(b.batch);
        REQUIRE(std::isfinite(s.kl_discrete_rel));
        const auto& net = b.learner.policy();
        const VectorX& g = net.params().grad;
        largest = std::max(largest, static_cast<double>(net.head().weight(g).row(0).cwiseAbs().maxCoeff()));
        largest = std::max(largest, static_cast<double>(std::abs(net.head().bias(g)(0))));
      }
      if (use_mask)
        CHECK(largest == 0.0);
      else
        CHECK(largest > 1e-6);
    }
  }
}

TEST_CASE("Masks: PolicyRunner acts and samples among the valid choices only", "[masks][policy]") {
  // A policy whose head favours choice 0 of dimension 0 (its bias), at any observation.
  SpaceSpec spec;
  spec.name = "masked-runner";
  spec.observation_dims = 2;
  spec.action_low = VectorX::Constant(1, -1.0f);
  spec.action_high = VectorX::Constant(1, 1.0f);
  PolicyConfig pc{.hidden = {8}};
  pc.initial_probs = {{0.7, 0.1, 0.1, 0.1}, {}};
  PolicyNetwork<Space> net(spec.observation_dims, pc);
  Rng init(1);
  net.init(init);
  PolicyRunner<Space> runner(net, spec);
  const VectorX obs = VectorX::Constant(2, 0.3f);
  REQUIRE(runner.act(obs).discrete[0] == 0);
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 1> mask = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 1>::Ones(7);
  mask(0) = 0;
  CHECK(runner.act(obs, mask).discrete[0] != 0);
  Rng rng(3);
  int zeros = 0, unmasked_zeros = 0;
  for (int k = 0; k < 10000; ++k) {
    zeros += runner.sample(obs, rng, mask).discrete[0] == 0 ? 1 : 0;
    unmasked_zeros += runner.sample(obs, rng).discrete[0] == 0 ? 1 : 0;
  }
  CHECK(zeros == 0);
  CHECK(unmasked_zeros > 6000);  // p = 0.7 unmasked
  mask.tail(3).setZero();        // dimension 1: nothing left
  CHECK_THROWS_WITH(runner.act(obs, mask),
                    Catch::Contains("PolicyRunner::act") && Catch::Contains("categorical dimension 1"));
  CHECK_THROWS_AS(runner.act(obs, Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 1>::Ones(6)), DimensionError);
}
