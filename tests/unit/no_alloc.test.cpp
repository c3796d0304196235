// SPDX-License-Identifier: Apache-2.0
// No heap allocation in forward/backward after the first call at a batch size. Two hooks:
// Eigen's own (EIGEN_RUNTIME_NO_MALLOC: every Eigen allocation asserts while forbidden; the
// assert is made to throw here, also in release builds) and a counting global operator new
// for everything else.
#include <cstdlib>
#include <new>
#include <stdexcept>

#define EIGEN_RUNTIME_NO_MALLOC
#define eigen_assert(x)                                                \
  do {                                                                 \
    if (!(x)) throw std::runtime_error("Eigen assertion failed: " #x); \
  } while (false)

#include <catch2/catch.hpp>

#include <hympo/agent/agent.hpp>
#include <hympo/distributions/hybrid.hpp>
#include <hympo/mpo/learner.hpp>
#include <hympo/networks/policy_network.hpp>
#include <hympo/networks/q_network.hpp>
#include <hympo/nn/adam.hpp>

#include "toy_envs.hpp"

// AddressSanitizer owns operator new/delete (and reports a replaced pair as mismatched), so the
// counting hook is only installed in builds without it; Eigen's hook runs everywhere.
#if defined(__SANITIZE_ADDRESS__)
#define HYMPO_COUNT_NEW 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HYMPO_COUNT_NEW 0
#endif
#endif
#ifndef HYMPO_COUNT_NEW
#define HYMPO_COUNT_NEW 1
#endif

namespace {
bool counting = false;
long news = 0;
}  // namespace

#if HYMPO_COUNT_NEW
// The replacement pair below is malloc/free on both sides; GCC cannot see that across the
// library's own calls and warns about a mismatch.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t n) {
  if (counting) ++news;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

using namespace hympo;
using Space = HybridSpace<Continuous<3>, Categorical<3>, Categorical<2>>;

namespace {
struct NoAlloc {
  NoAlloc() {
    news = 0;
    counting = true;
    Eigen::internal::set_is_malloc_allowed(false);
  }
  ~NoAlloc() {
    Eigen::internal::set_is_malloc_allowed(true);
    counting = false;
  }
};

template <class F>
long allocations_during(F&& f) {
  {
    NoAlloc guard;
    f();
  }
  return news;
}
}  // namespace

TEST_CASE("Eigen's hook is live: a fresh matrix allocation throws while forbidden", "[no_alloc]") {
  if (!HYMPO_COUNT_NEW) WARN("AddressSanitizer build: only Eigen's allocation hook is checked here");
  NoAlloc guard;
  CHECK_THROWS(MatrixX(100, 100));
}

TEST_CASE("Policy and Q-network forward/backward allocate nothing after warm-up", "[no_alloc]") {
  Rng rng(1);
  PolicyNetwork<Space> pi(10, {.hidden = {64, 64, 64}});
  pi.init(rng);
  QNetwork<Space> q(10, {.hidden = {128, 128, 128}});
  q.init(rng);
  nn::Adam<Scalar> adam_pi(pi.params().size(), {}), adam_q(q.params().size(), {});
  const int states = 96, n = 20;
  const MatrixX obs = MatrixX::Random(10, states);
  HybridDistribution<Space> old, cur;
  ActionBatch<Space> a;
  RowVectorX lp, w = RowVectorX::Constant(states * n, 1.0f / n);
  DistributionGrad<Space, Scalar> g;
  MatrixX km, ks, kd;
  const VectorX coeff = VectorX::Ones(3), coeff_d = VectorX::Ones(2);
  auto step = [&] {
    pi.forward(obs, old);
    old.sample(rng, n, a);
    old.log_prob(a, n, lp);
    const MatrixX& qv = q.forward(obs, a, n);
    q.params().zero_grad();
    q.backward(obs, a, n, qv);
    adam_q.step(q.params().value, q.params().grad);
    pi.forward(obs, cur);
    g.resize(states);
    g.set_zero();
    weighted_log_likelihood(old, cur, a, n, w, -1.0f, g);
    kl_mean(old, cur, km);
    kl_std(old, cur, ks);
    kl_categorical(old, cur, kd);
    accumulate_kl_mean_grad(old, cur, coeff, g);
    accumulate_kl_std_grad(old, cur, coeff, g);
    accumulate_kl_categorical_grad(old, cur, coeff_d, g);
    chain_std_raw(cur, g);
    pi.params().zero_grad();
    pi.backward(obs, g);
    adam_pi.step(pi.params().value, pi.params().grad);
  };
  step();  // warm-up: buffers are sized here
  long count = -1;
  CHECK_NOTHROW(count = allocations_during(step));  // an Eigen allocation would throw here
  CHECK(count == 0);                                // and any other operator new is counted
}

TEST_CASE("A whole learner step allocates nothing after warm-up, at 1 and 2 threads", "[no_alloc][learner]") {
  EnvSpec spec;
  spec.name = "synthetic";
  spec.observation_dims = 6;
  spec.action_low = VectorX::Constant(3, -1.0f);
  spec.action_high = VectorX::Constant(3, 1.0f);
  for (int threads : {1, 2})
    for (bool per_dim : {false, true}) {
      INFO("learner threads = " << threads << ", per-dim constraints = " << per_dim);
      MpoConfig m;
      m.per_dim_constraints = per_dim;
      m.target_update_period = 2;  // the target copy is inside the measured steps too
      m.grad_clip = 40;
      Learner<Space> learner(spec, m, PolicyConfig{.hidden = {64, 64}}, QConfig{.hidden = {64, 64}}, 1);
      learner.set_threads(threads);  // the pool's threads start here, before the measured steps
      const Index B = 96, T = 3;     // 288 replayed columns: two column blocks; 64 rows: two row blocks
      SequenceBatch<Space> batch;
      batch.resize(6, B, T);
      Rng rng(4);
      batch.observations.setRandom();
      for (Index c = 0; c < B * T; ++c) {
        batch.actions.continuous.col(c).setRandom();
        batch.actions.discrete(0, c) = static_cast<int>(rng.uniform_int(3));
        batch.actions.discrete(1, c) = static_cast<int>(rng.uniform_int(2));
      }
      batch.rewards.setRandom();
      batch.discounts.setOnes();
      batch.behaviour_log_probs.setConstant(-2.0f);
      learner.step(batch);  // warm-up
      long count = -1;
      CHECK_NOTHROW(count = allocations_during([&] {
                      for (int i = 0; i < 3; ++i) learner.step(batch);
                    }));
      CHECK(count == 0);
    }
}

TEST_CASE("Agent::act allocates nothing after the first call", "[no_alloc][agent]") {
  toy::PointMass env;
  AgentConfig c = AgentConfig::small();
  c.replay.capacity = 1000;
  Agent<toy::PointMass> agent(env.spec(), c, 1);
  VectorX obs(2);
  obs << 0.3f, -0.1f;
  agent.act(obs);
  long count = -1;
  CHECK_NOTHROW(count = allocations_during([&] {
                  for (int i = 0; i < 5; ++i) agent.act(obs);
                }));
  CHECK(count == 0);
}

TEST_CASE("PolicyRunner::act and ::sample allocate nothing, from the first call", "[no_alloc][policy]") {
  toy::PointMass env;
  AgentConfig c = AgentConfig::small();
  c.replay.capacity = 1000;
  Agent<toy::PointMass> agent(env.spec(), c, 1);
  PolicyRunner<toy::PointMass::action_space> runner(agent.learner().policy(), env.spec());
  VectorX obs(2);
  obs << 0.3f, -0.1f;
  Rng rng(3);
  long count = -1;
  CHECK_NOTHROW(count = allocations_during([&] {
                  for (int i = 0; i < 5; ++i) {
                    runner.act(obs);
                    runner.sample(obs, rng);
                  }
                }));
  CHECK(count == 0);
}
