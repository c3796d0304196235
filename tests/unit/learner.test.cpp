// SPDX-License-Identifier: Apache-2.0
// The whole learner step on one-state bandits with known optima (continuous-only,
// discrete-only, hybrid): discount 0 makes the Retrace target the reward, so the critic learns
// the reward function and the policy must converge to its maximiser, with every per-step KL
// within 2x its bound once the multipliers have settled. Plus determinism and config checks.
#include <catch2/catch.hpp>

#include <hympo/mpo/learner.hpp>
#include <hympo/mpo/synthetic.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>
#include "tolerance.hpp"

using namespace hympo;

namespace {
template <class Space>
struct Bandit {
  std::function<double(const Action<Space>&)> reward;
  Learner<Space> learner;
  Rng rng{99};
  SequenceBatch<Space> batch;
  HybridDistribution<Space> pi;
  ActionBatch<Space> a;
  RowVectorX lp;

  static SpaceSpec spec() {
    SpaceSpec s;
    s.name = "bandit";
    s.observation_dims = 1;
    s.action_low = VectorX::Constant(Space::continuous_dims, -2.0f);
    s.action_high = VectorX::Constant(Space::continuous_dims, 2.0f);
    return s;
  }
  static MpoConfig mpo() {
    MpoConfig m;
    m.discount = 0.0;
    m.epsilon_mean = 1e-2;
    m.epsilon_std = 1e-3;
    m.epsilon_discrete = 1e-2;
    m.target_update_period = 5;
    m.policy_optimizer.learning_rate = 1e-3;
    m.critic_optimizer.learning_rate = 3e-3;
    return m;
  }
  Bandit(std::function<double(const Action<Space>&)> r, std::uint64_t seed)
      : reward(std::move(r)),
        learner(spec(), mpo(), PolicyConfig{.hidden = {32, 32}}, QConfig{.hidden = {64, 64}}, seed) {}

  UpdateStats step(Index B = 64) {
    batch.resize(1, B, 1);
    batch.observations.setOnes();
    const MatrixX obs = MatrixX::Ones(1, B);
    learner.policy().forward(obs, pi);  // behaviour = the current policy
    pi.sample(rng, 1, a);
    pi.log_prob(a, 1, lp);
    batch.actions = a;
    for (Index i = 0; i < B; ++i) {
      Action<Space> ai = a.get(i);
      for (Index d = 0; d < Space::continuous_dims; ++d) ai.continuous(d) = std::clamp(ai.continuous(d), -2.0f, 2.0f);
      batch.rewards(i) = static_cast<float>(reward(ai));
      batch.discounts(i) = 0.0f;
      batch.behaviour_log_probs(i) = lp(i);
    }
    return learner.step(batch);
  }
  void current(const MatrixX& obs) { learner.policy().forward(obs, pi); }
};

template <class B>
void run_and_check_kls(B& bandit, int steps, int settle) {
  for (int i = 0; i < steps; ++i) {
    const UpdateStats s = bandit.step();
    if (std::getenv("HYMPO_TRACE") && i % 25 == 0) {
      bandit.current(MatrixX::Ones(1, 1));
      std::printf("%d mean %s std %s eta %.3g klm %.2f kls %.2f am %.3g as %.3g q %.3f\n", i,
                  bandit.pi.mean.size() ? std::to_string(bandit.pi.mean(0, 0)).c_str() : "-",
                  bandit.pi.std.size() ? std::to_string(bandit.pi.std(0, 0)).c_str() : "-", s.temperature,
                  s.kl_mean_rel, s.kl_std_rel, s.alpha_mean, s.alpha_std, s.q_mean);
    }
    REQUIRE(std::isfinite(s.critic_loss));
    if (i >= settle) {
      INFO("step " << i);
      CHECK(s.kl_mean_rel < 2.0);
      CHECK(s.kl_std_rel < 2.0);
      CHECK(s.kl_discrete_rel < 2.0);
    }
  }
}
}  // namespace

TEST_CASE("Continuous bandit: the mean converges to the maximiser", "[learner][bandit]") {
  using Space = HybridSpace<Continuous<1>>;
  Bandit<Space> b([](const Action<Space>& a) { return -std::pow(a.continuous(0) - 0.7, 2); }, 1);
  run_and_check_kls(b, 400, 100);
  b.current(MatrixX::Ones(1, 1));
  CHECK_THAT(b.pi.mean(0, 0), tol::near(0.7, tol::approx_rel, 0.05));
  CHECK(b.pi.std(0, 0) < 0.5);  // started at 1.0
}

TEST_CASE("Discrete bandit: the best arm dominates", "[learner][bandit]") {
  using Space = HybridSpace<Categorical<3>>;
  const double r[3] = {0.1, 1.0, 0.3};
  Bandit<Space> b([&](const Action<Space>& a) { return r[a.discrete[0]]; }, 2);
  run_and_check_kls(b, 300, 100);
  b.current(MatrixX::Ones(1, 1));
  CHECK(std::exp(b.pi.log_probs(1, 0)) > 0.9);
}

TEST_CASE("Exact E-step over the discrete part: the bandits' optima as with sampling", "[learner][bandit][exact]") {
  // Every joint choice weighted exactly (2 x 3 = 6 <= the limit), each with the N
  // continuous samples; the discrete bandit's best arm and the hybrid bandit's arm-specific
  // optimum must be found as with the sampled E-step.
  using Space = HybridSpace<Continuous<1>, Categorical<2>, Categorical<3>>;
  const double bonus[3] = {0.0, 0.6, 0.2};
  auto reward = [&](const Action<Space>& a) {
    const double x = a.continuous(0);
    const double arm = a.discrete[0] == 0 ? -std::pow(x - 0.5, 2) : 0.5 - std::pow(x + 0.8, 2);
    return arm + bonus[a.discrete[1]];
  };
  const std::uint64_t seed = std::getenv("SEED") ? std::strtoull(std::getenv("SEED"), nullptr, 10) : 3;
  Bandit<Space> b(reward, seed);
  MpoConfig m = Bandit<Space>::mpo();
  m.exact_discrete_limit = 6;
  m.action_samples = 8;  // 48 critic values per state
  b.learner =
      Learner<Space>(Bandit<Space>::spec(), m, PolicyConfig{.hidden = {16, 16}}, QConfig{.hidden = {32, 32}}, seed);
  run_and_check_kls(b, 500, 150);
  b.current(MatrixX::Ones(1, 1));
  CHECK(std::exp(b.pi.log_probs(1, 0)) > 0.9);      // arm 1 of the first dim
  CHECK(std::exp(b.pi.log_probs(2 + 1, 0)) > 0.9);  // choice 1 of the second
  CHECK_THAT(b.pi.mean(0, 0), tol::near(-0.8, tol::approx_rel, 0.1));
  // Off (limit 5 < 6): the same learner samples the discrete part; the steps differ.
  m.exact_discrete_limit = 5;
  Bandit<Space> x(reward, 3), y(reward, 3);
  x.learner = Learner<Space>(Bandit<Space>::spec(), m, PolicyConfig{.hidden = {8}}, QConfig{.hidden = {8}}, 3);
  m.exact_discrete_limit = 6;
  y.learner = Learner<Space>(Bandit<Space>::spec(), m, PolicyConfig{.hidden = {8}}, QConfig{.hidden = {8}}, 3);
  CHECK_FALSE(x.step() == y.step());
}

TEST_CASE("Hybrid bandit: best arm and its own best continuous value", "[learner][bandit]") {
  using Space = HybridSpace<Continuous<1>, Categorical<2>>;
  Bandit<Space> b(
      [](const Action<Space>& a) {
        const double x = a.continuous(0);
        return a.discrete[0] == 0 ? -std::pow(x - 0.5, 2) : 0.5 - std::pow(x + 0.8, 2);
      },
      3);
  run_and_check_kls(b, 500, 150);
  b.current(MatrixX::Ones(1, 1));
  CHECK(std::exp(b.pi.log_probs(1, 0)) > 0.9);
  CHECK_THAT(b.pi.mean(0, 0), tol::near(-0.8, tol::approx_rel, 0.1));
}

TEST_CASE("Two learners with the same seed give bit-identical UpdateStats for 200 steps", "[learner][determinism]") {
  using Space = HybridSpace<Continuous<2>, Categorical<3>>;
  auto reward = [](const Action<Space>& a) {
    return -std::pow(a.continuous(0) - 0.3, 2) - std::abs(a.continuous(1)) + (a.discrete[0] == 2 ? 0.5 : 0.0);
  };
  Bandit<Space> x(reward, 42), y(reward, 42), z(reward, 43);
  bool all_equal = true, any_differs_other_seed = false;
  for (int i = 0; i < 200; ++i) {
    const UpdateStats a = x.step(), b = y.step(), c = z.step();
    all_equal = all_equal && a == b;
    any_differs_other_seed = any_differs_other_seed || !(a == c);
  }
  CHECK(all_equal);
  CHECK(x.learner.policy().params().value == y.learner.policy().params().value);
  CHECK(any_differs_other_seed);
}

TEST_CASE("Learner::step rejects a batch of the wrong observation size", "[learner]") {
  using Space = HybridSpace<Continuous<1>>;
  Learner<Space> l(Bandit<Space>::spec(), MpoConfig{}, PolicyConfig{.hidden = {8}}, QConfig{.hidden = {8}}, 1);
  SequenceBatch<Space> b;
  b.resize(3, 4, 2);
  CHECK_THROWS_AS(l.step(b), DimensionError);
}

TEST_CASE("MpoConfig::validate names every invalid field", "[learner][config]") {
  using F = std::function<void(MpoConfig&)>;
  const std::vector<std::pair<std::string, F>> cases = {
      {"epsilon", [](MpoConfig& c) { c.epsilon = 0; }},
      {"epsilon_mean", [](MpoConfig& c) { c.epsilon_mean = -1; }},
      {"epsilon_std", [](MpoConfig& c) { c.epsilon_std = std::nan(""); }},
      {"epsilon_discrete", [](MpoConfig& c) { c.epsilon_discrete = 0; }},
      {"action_samples", [](MpoConfig& c) { c.action_samples = 0; }},
      {"discount", [](MpoConfig& c) { c.discount = 1.5; }},
      {"retrace_lambda", [](MpoConfig& c) { c.retrace_lambda = -0.1; }},
      {"target_update_period", [](MpoConfig& c) { c.target_update_period = 0; }},
      {"init_temperature", [](MpoConfig& c) { c.init_temperature = 0; }},
      {"init_alpha_mean", [](MpoConfig& c) { c.init_alpha_mean = -2; }},
      {"init_alpha_std", [](MpoConfig& c) { c.init_alpha_std = 0; }},
      {"init_alpha_discrete", [](MpoConfig& c) { c.init_alpha_discrete = 0; }},
      {"dual_raw_min", [](MpoConfig& c) { c.dual_raw_min = 1; }},
      {"grad_clip", [](MpoConfig& c) { c.grad_clip = -1; }},
      {"policy_optimizer.learning_rate", [](MpoConfig& c) { c.policy_optimizer.learning_rate = 0; }},
      {"critic_optimizer.beta1", [](MpoConfig& c) { c.critic_optimizer.beta1 = 1.0; }},
      {"dual_optimizer.epsilon", [](MpoConfig& c) { c.dual_optimizer.epsilon = 0; }},
  };
  CHECK_NOTHROW(MpoConfig{}.validate());
  for (const auto& [field, mutate] : cases) {
    MpoConfig c;
    mutate(c);
    INFO(field);
    CHECK_THROWS_WITH(c.validate(), Catch::Contains("MpoConfig." + field + " = "));
  }
}

TEST_CASE("Padded transitions contribute exactly nothing to a learner step", "[learner][padding]") {
  // Two learners with the same seed step on batches that differ only in their padded columns
  // (mask 0): garbage observations, actions, rewards and log-probs in one. Every statistic and
  // every parameter must come out bit-identical. A third learner sees the garbage unmasked, to
  // show the garbage would change the step.
  using Space = HybridSpace<Continuous<2>, Categorical<3>>;
  SpaceSpec spec = Bandit<Space>::spec();
  spec.observation_dims = 3;
  MpoConfig m;
  PolicyConfig pc{.hidden = {16, 16}};
  QConfig qc{.hidden = {16, 16}};
  const Index B = 6, T = 4;
  SequenceBatch<Space> clean;
  mpo::fill_synthetic_batch(spec, B, T, 3, clean);
  // Sequences 1 and 4 end early: 1 after one step (a terminal), 4 after three (a time limit).
  auto pad = [&](SequenceBatch<Space>& b, Index seq, Index real) {
    for (Index t = real; t < T; ++t) {
      const Index c = t * B + seq;
      b.mask(c) = 0.0f;
      b.rewards(c) = 0.0f;
      b.discounts(c) = 0.0f;
      b.behaviour_log_probs(c) = 0.0f;
      b.observations.col((t + 1) * B + seq) = b.observations.col(real * B + seq);
    }
  };
  pad(clean, 1, 1);
  clean.discounts(0 * B + 1) = 0.0f;
  pad(clean, 4, 3);
  SequenceBatch<Space> dirty = clean;
  Rng g(77);
  for (Index c = 0; c < B * T; ++c) {
    if (dirty.mask(c) != 0.0f) continue;
    dirty.rewards(c) = static_cast<float>(100 * g.normal());
    dirty.discounts(c) = 1.0f;
    dirty.behaviour_log_probs(c) = static_cast<float>(-5 * g.uniform());
    dirty.actions.continuous.col(c) << static_cast<float>(g.normal()), static_cast<float>(g.normal());
    dirty.actions.discrete(0, c) = static_cast<int>(g.uniform_int(3));
    const Index t = c / B, seq = c % B;
    for (Index i = 0; i < 3; ++i) dirty.observations(i, (t + 1) * B + seq) = static_cast<float>(10 * g.normal());
  }
  SequenceBatch<Space> unmasked = dirty;
  unmasked.mask.setOnes();
  Learner<Space> a(spec, m, pc, qc, 9), b(spec, m, pc, qc, 9), c(spec, m, pc, qc, 9);
  bool same = true, differs = false;
  for (int i = 0; i < 20; ++i) {
    const UpdateStats sa = a.step(clean), sb = b.step(dirty), sc = c.step(unmasked);
    same = same && sa == sb;
    differs = differs || !(sa == sc);
  }
  CHECK(same);
  CHECK(a.policy().params().value == b.policy().params().value);
  CHECK(a.critic().params().value == b.critic().params().value);
  CHECK(a.duals_raw() == b.duals_raw());
  CHECK(differs);
  CHECK_FALSE(a.critic().params().value == c.critic().params().value);
  SequenceBatch<Space> none = clean;
  none.mask.setZero();
  CHECK_THROWS_AS(a.step(none), Error);
}

TEST_CASE("The action penalty holds a bandit's mean at the bounds, and without it the mean drifts out",
          "[learner][bandit][penalty][.slow]") {
  // Reward rises with the action up to the bound 2; the critic sees the clipped action, so its
  // Q is flat past the bound and only the penalty holds the mean back.
  using Space = HybridSpace<Continuous<1>>;
  auto reward = [](const Action<Space>& a) { return static_cast<double>(a.continuous(0)); };
  const std::uint64_t seed = std::getenv("SEED") ? std::strtoull(std::getenv("SEED"), nullptr, 10) : 4;
  double worst[2] = {0, 0}, last[2] = {0, 0};
  for (int on = 0; on < 2; ++on) {
    Bandit<Space> b(reward, seed);
    MpoConfig m = Bandit<Space>::mpo();
    m.action_penalty = on == 1;
    m.action_samples = 10;
    b.learner =
        Learner<Space>(Bandit<Space>::spec(), m, PolicyConfig{.hidden = {16, 16}}, QConfig{.hidden = {32, 32}}, seed);
    for (int i = 0; i < 2000; ++i) {
      const UpdateStats s = b.step();
      REQUIRE(std::isfinite(s.critic_loss));
      b.current(MatrixX::Ones(1, 1));
      if (i >= 1000) worst[on] = std::max(worst[on], static_cast<double>(b.pi.mean(0, 0)));
      if (std::getenv("HYMPO_TRACE") && i % 100 == 0)
        std::printf("penalty %d step %d mean %.3f std %.3f eta_p %.3g violation %.3f\n", on, i, b.pi.mean(0, 0),
                    b.pi.std(0, 0), s.penalty_temperature, s.penalty_violation);
    }
    last[on] = b.pi.mean(0, 0);
  }
  // Without the penalty the mean runs far out: its maximum over steps 1000-2000 was 5.0-5.4
  // for seeds 4-8. With it the mean stays near the bound, just above it: the penalty's KL bound
  // (1e-3 per step) against the sampling noise: at most 2.30-2.57 for those seeds, and falling
  // (2.00-2.30 at step 3000 in traces). The thresholds sit between the two behaviours.
  INFO("seed " << seed << ": worst mean without / with the penalty " << worst[0] << " / " << worst[1]);
  CHECK(last[0] > 3.5);
  CHECK(worst[1] < 3.0);
  CHECK(last[1] > 1.8);  // the penalty does not push the mean off the best action
}
