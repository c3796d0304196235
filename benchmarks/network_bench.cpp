// SPDX-License-Identifier: Apache-2.0
// Forward + backward of the paper's networks at the paper's batch, next to a plain Eigen GEMM of
// exactly the same shapes measured in the same binary (foundation issue, item 9):
//   Q-network 500-500-500, input 36 obs + 2 continuous + one-hot(3) = 41, 3072 states x 20 actions
//   policy network 200-200-200, 36 obs, 3072 states.
// Each benchmark reports FLOP/s over the GEMM FLOPs of the pass (activations, layer norm and the
// one-hot gather are extra work the network does within the same time).
#include <benchmark/benchmark.h>

#include <hympo/networks/policy_network.hpp>
#include <hympo/networks/q_network.hpp>

#include <vector>

using namespace hympo;

namespace {
using Space = HybridSpace<Continuous<2>, Categorical<3>>;
constexpr Index kObs = 36, kStates = 3072, kSamples = 20;

struct Shape {
  Index m, n, k;
  bool ta, tb;
};
double flops(const std::vector<Shape>& shapes) {
  double f = 0;
  for (const auto& s : shapes) f += 2.0 * double(s.m) * double(s.n) * double(s.k);
  return f;
}

// The GEMMs QNetwork::forward + backward issue (see q_network.hpp), in order.
std::vector<Shape> q_shapes(const std::vector<Index>& h, Index states, Index n) {
  const Index m = states * n, dc = Space::continuous_dims;
  std::vector<Shape> s;
  s.push_back({h[0], states, kObs, false, false});  // W_o obs
  s.push_back({h[0], m, dc, false, false});         // W_c a_c
  for (std::size_t l = 1; l < h.size(); ++l) s.push_back({h[l], m, h[l - 1], false, false});
  s.push_back({1, m, h.back(), false, false});  // output
  s.push_back({1, h.back(), m, false, true});   // dW_out
  s.push_back({h.back(), m, 1, true, false});   // dh_last
  for (std::size_t l = h.size() - 1; l >= 1; --l) {
    s.push_back({h[l], h[l - 1], m, false, true});  // dW_l
    s.push_back({h[l - 1], m, h[l], true, false});  // dh_{l-1}
  }
  s.push_back({h[0], kObs, states, false, true});  // dW_o
  s.push_back({h[0], dc, m, false, true});         // dW_c
  return s;
}

std::vector<Shape> policy_shapes(const std::vector<Index>& h, Index states, Index out) {
  std::vector<Shape> s;
  Index in = kObs;
  for (Index w : h) {
    s.push_back({w, states, in, false, false});
    in = w;
  }
  s.push_back({out, states, in, false, false});
  s.push_back({out, in, states, false, true});
  s.push_back({in, states, out, true, false});
  for (std::size_t l = h.size() - 1; l >= 1; --l) {
    s.push_back({h[l], h[l - 1], states, false, true});
    s.push_back({h[l - 1], states, h[l], true, false});
  }
  s.push_back({h[0], kObs, states, false, true});
  return s;
}

void plain_eigen(benchmark::State& state, const std::vector<Shape>& shapes) {
  std::vector<MatrixXT<float>> a, b, c;
  for (const auto& s : shapes) {
    a.push_back(MatrixXT<float>::Random(s.ta ? s.k : s.m, s.ta ? s.m : s.k));
    b.push_back(MatrixXT<float>::Random(s.tb ? s.n : s.k, s.tb ? s.k : s.n));
    c.push_back(MatrixXT<float>::Zero(s.m, s.n));
  }
  for (std::size_t i = 0; i < shapes.size(); ++i) c[i].setZero();  // touch every output once
  for (auto _ : state) {
    for (std::size_t i = 0; i < shapes.size(); ++i) {
      const auto& s = shapes[i];
      if (!s.ta && !s.tb)
        c[i].noalias() = a[i] * b[i];
      else if (s.ta && !s.tb)
        c[i].noalias() = a[i].transpose() * b[i];
      else if (!s.ta && s.tb)
        c[i].noalias() = a[i] * b[i].transpose();
      else
        c[i].noalias() = a[i].transpose() * b[i].transpose();
    }
    benchmark::ClobberMemory();
  }
  state.counters["FLOP/s"] = benchmark::Counter(flops(shapes), benchmark::Counter::kIsIterationInvariantRate);
}

const std::vector<Index> kQHidden{500, 500, 500}, kPiHidden{200, 200, 200};

void BM_QNetwork_ForwardBackward(benchmark::State& state) {
  QNetwork<Space> q(kObs, {.hidden = kQHidden});
  Rng rng(1);
  q.init(rng);
  const MatrixX obs = MatrixX::Random(kObs, kStates);
  ActionBatch<Space> a(kStates * kSamples);
  a.continuous.setRandom();
  for (Index c = 0; c < a.cols(); ++c) a.discrete(0, c) = static_cast<int>(rng.uniform_int(3));
  const MatrixX dq = MatrixX::Random(1, kStates * kSamples);
  q.forward(obs, a, kSamples);  // warm-up: buffers are sized on the first call
  q.backward(obs, a, kSamples, dq);
  for (auto _ : state) {
    q.forward(obs, a, kSamples);
    q.backward(obs, a, kSamples, dq);
    benchmark::ClobberMemory();
  }
  state.counters["FLOP/s"] =
      benchmark::Counter(flops(q_shapes(kQHidden, kStates, kSamples)), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_QNetwork_EigenGemmSameShapes(benchmark::State& state) {
  plain_eigen(state, q_shapes(kQHidden, kStates, kSamples));
}

void BM_Policy_ForwardBackward(benchmark::State& state) {
  PolicyNetwork<Space> pi(kObs, {.hidden = kPiHidden});
  Rng rng(2);
  pi.init(rng);
  const MatrixX obs = MatrixX::Random(kObs, kStates);
  HybridDistribution<Space> d;
  DistributionGrad<Space, Scalar> g;
  g.resize(kStates);
  g.mean.setRandom();
  g.std_raw.setRandom();
  g.logits.setRandom();
  pi.forward(obs, d);  // warm-up
  pi.backward(obs, g);
  for (auto _ : state) {
    pi.forward(obs, d);
    pi.backward(obs, g);
    benchmark::ClobberMemory();
  }
  const Index out = 2 * Space::continuous_dims + Space::logits_dims;
  state.counters["FLOP/s"] =
      benchmark::Counter(flops(policy_shapes(kPiHidden, kStates, out)), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Policy_EigenGemmSameShapes(benchmark::State& state) {
  plain_eigen(state, policy_shapes(kPiHidden, kStates, 2 * Space::continuous_dims + Space::logits_dims));
}
}  // namespace

BENCHMARK(BM_QNetwork_ForwardBackward)->Unit(benchmark::kMillisecond)->MinTime(5.0);
BENCHMARK(BM_QNetwork_EigenGemmSameShapes)->Unit(benchmark::kMillisecond)->MinTime(5.0);
BENCHMARK(BM_Policy_ForwardBackward)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_Policy_EigenGemmSameShapes)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_MAIN();
