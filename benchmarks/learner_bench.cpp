// SPDX-License-Identifier: Apache-2.0
// hympo_learner_bench: times one full Hybrid MPO learner step (target policy + N samples per
// state, target critic on them, Retrace, critic update, E-step, M-step, duals) on synthetic
// data. Flags match benchmarks/peer/torch_mpo.py so the two can be compared in the same run.
// Prints the step's GEMM FLOPs, same-run GEMM figures for the step's dominant shape (Eigen's
// operator*, and nn::gemm: the backend the learner uses, OpenBLAS in a -DHYMPO_BLAS=openblas
// build, with the CPU kernel OpenBLAS chose), and as its last line:  learner_step updates_per_s=<x> s_per_update=<y>.
// With --dynamic the action space is DynamicSpace of the same shape (the run-time-sized path), for any shape.
#include <CLI/CLI.hpp>
#include <hympo/hympo.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

using namespace hympo;

namespace {
struct Flags {
  Index obs = 8, dc = 2, dd = 2, k = 3, batch = 256, seq = 5;
  int samples = 20;
  std::vector<Index> policy_hidden{256, 256}, q_hidden{256, 256};
  int threads = 1;
  double seconds = 3.0;
  bool dynamic = false;
};

// GEMM FLOPs of forward (and backward) passes, counted the way the networks compute them.
double mlp_flops(Index in, const std::vector<Index>& h, Index out, double cols, bool backward) {
  double f = 0;
  Index prev = in;
  std::vector<Index> dims = h;
  dims.push_back(out);
  for (std::size_t l = 0; l < dims.size(); ++l) {
    const double layer = 2.0 * cols * static_cast<double>(prev) * static_cast<double>(dims[l]);
    f += layer;                                      // forward
    if (backward) f += layer + (l > 0 ? layer : 0);  // weight grad + input grad (not for the input)
    prev = dims[l];
  }
  return f;
}
double critic_flops(const Flags& fl, double states, double cols, bool backward) {
  // First layer split: W_o once per state, W_c on every column, the one-hot part is a gather.
  const double h0 = static_cast<double>(fl.q_hidden[0]);
  double f = 2.0 * states * static_cast<double>(fl.obs) * h0 + 2.0 * cols * static_cast<double>(fl.dc) * h0;
  if (backward) f *= 2;
  std::vector<Index> rest(fl.q_hidden.begin() + 1, fl.q_hidden.end());
  f += mlp_flops(fl.q_hidden[0], rest, 1, cols, backward) - (backward ? 0.0 : 0.0);
  return f;
}
double step_flops(const Flags& fl) {
  const double B = static_cast<double>(fl.batch), T = static_cast<double>(fl.seq), N = fl.samples;
  const Index pout = 2 * fl.dc + fl.dd * fl.k;
  double f = 0;
  f += mlp_flops(fl.obs, fl.policy_hidden, pout, B * (T + 1), false);  // target policy, all states
  f += critic_flops(fl, B * (T + 1), B * (T + 1) * N, false);          // target critic, samples
  f += critic_flops(fl, B * T, B * T, false);                          // target critic, replayed
  f += critic_flops(fl, B * T, B * T, true);                           // online critic fwd + bwd
  f += mlp_flops(fl.obs, fl.policy_hidden, pout, B * T, true);         // online policy fwd + bwd
  return f;
}

// GFLOP/s of `product` (an m x k times k x n product) repeated for `seconds` after one warm-up call.
template <class Product>
double gemm_rate(Index m, Index k, Index n, double seconds, Product&& product) {
  product();  // warm-up
  int reps = 0;
  const auto t0 = std::chrono::steady_clock::now();
  double el = 0;
  while (el < seconds) {
    product();
    ++reps;
    el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return 2.0 * static_cast<double>(m * k * n) * reps / el / 1e9;
}

// Eigen's operator*, and the same product through nn::gemm, the learner's own GEMM (its
// backend: Eigen's blocked kernel, or OpenBLAS with HYMPO_BLAS).
double eigen_gemm_gflops(Index m, Index k, Index n, double seconds) {
  MatrixX a = MatrixX::Random(m, k), b = MatrixX::Random(k, n), c(m, n);
  return gemm_rate(m, k, n, seconds, [&] { c.noalias() = a * b; });
}
double backend_gemm_gflops(Index m, Index k, Index n, double seconds) {
  MatrixX a = MatrixX::Random(m, k), b = MatrixX::Random(k, n), c = MatrixX::Zero(m, n);
  nn::GemmWorkspace<float> ws;
  return gemm_rate(m, k, n, seconds, [&] { nn::gemm(c, a, false, b, false, 1.0f, ws); });
}

const char* gemm_backend() {
#if HYMPO_BLAS_OPENBLAS
  return "openblas";
#else
  return "eigen";
#endif
}

std::string blas_kernel() {
#if HYMPO_BLAS_OPENBLAS
  return openblas_get_corename();
#else
  return "none";
#endif
}

template <class Space>
int run(const Flags& fl) {
  EnvSpec spec;
  spec.name = "synthetic";
  spec.observation_dims = fl.obs;
  spec.action_low = VectorX::Constant(fl.dc, -1.0f);
  spec.action_high = VectorX::Constant(fl.dc, 1.0f);
  spec.action_choices.assign(static_cast<std::size_t>(fl.dd), static_cast<int>(fl.k));
  MpoConfig m;
  m.action_samples = fl.samples;
  Learner<Space> learner(spec, m, PolicyConfig{.hidden = fl.policy_hidden}, QConfig{.hidden = fl.q_hidden}, 1);
  const auto& shape = learner.shape();
  SequenceBatch<Space> batch;
  batch.actions.set_shape(shape);
  batch.resize(fl.obs, fl.batch, fl.seq);
  Rng rng(2);
  for (Index i = 0; i < batch.observations.size(); ++i) batch.observations.data()[i] = static_cast<float>(rng.normal());
  for (Index c = 0; c < batch.actions.cols(); ++c) {
    for (Index d = 0; d < shape.continuous(); ++d)
      batch.actions.continuous(d, c) = static_cast<float>(rng.uniform(-1, 1));
    for (Index d = 0; d < shape.discrete(); ++d)
      batch.actions.discrete(d, c) =
          static_cast<int>(rng.uniform_int(static_cast<std::uint64_t>(shape.choices(static_cast<std::size_t>(d)))));
    batch.rewards(c) = static_cast<float>(rng.normal());
    batch.discounts(c) = 1.0f;
    batch.behaviour_log_probs(c) = -1.0f;
  }
  learner.set_threads(fl.threads);
  for (int i = 0; i < 3; ++i) learner.step(batch);  // warm-up: buffers are sized here
  const double flops = step_flops(fl);
  std::printf("config obs=%td dc=%td dd=%td k=%td batch=%td seq=%td samples=%d threads=%d space=%s\n", fl.obs, fl.dc,
              fl.dd, fl.k, fl.batch, fl.seq, fl.samples, learner.threads(),
              is_dynamic_space<Space> ? "dynamic" : "compile-time");
  std::printf("step_gflop=%.4f\n", flops / 1e9);
  // The dominant GEMM: the target critic's second layer over the B(T+1)N sampled columns.
  const Index cols = fl.batch * (fl.seq + 1) * fl.samples;
  const Index h1 = fl.q_hidden.size() > 1 ? fl.q_hidden[1] : 1;
  const double g = eigen_gemm_gflops(h1, fl.q_hidden[0], cols, std::min(1.0, fl.seconds / 3));
  std::printf("gemm_gflops=%.1f shape=%tdx%tdx%td roof_s_per_update=%.6f\n", g, h1, fl.q_hidden[0], cols,
              flops / (g * 1e9));
  const double gb = backend_gemm_gflops(h1, fl.q_hidden[0], cols, std::min(1.0, fl.seconds / 3));
  std::printf("backend=%s blas_kernel=%s backend_gemm_gflops=%.1f backend_roof_s_per_update=%.6f\n", gemm_backend(),
              blas_kernel().c_str(), gb, flops / (gb * 1e9));
  std::vector<double> times;
  const auto t0 = std::chrono::steady_clock::now();
  double total = 0;
  while (total < fl.seconds || times.size() < 5) {
    const auto a = std::chrono::steady_clock::now();
    learner.step(batch);
    const auto b = std::chrono::steady_clock::now();
    times.push_back(std::chrono::duration<double>(b - a).count());
    total = std::chrono::duration<double>(b - t0).count();
  }
  std::sort(times.begin(), times.end());
  const double med = times[times.size() / 2];
  std::printf("steps=%zu median_s=%.6f achieved_gflops=%.1f\n", times.size(), med, flops / med / 1e9);
  std::printf("learner_step updates_per_s=%.2f s_per_update=%.6f\n", 1.0 / med, med);
  return 0;
}

// D categorical dims of K choices each (a humanoid's 21 joints, discretized).
template <int K, std::size_t... I>
auto repeated_categorical(std::index_sequence<I...>)
    -> HybridSpace<std::conditional_t<I == 0 || true, Categorical<K>, void>...>;
template <int D, int K>
using Categoricals = decltype(repeated_categorical<K>(std::make_index_sequence<D>{}));

template <int DC, int DD, int K>
struct Combo {
  static int go(const Flags& f) {
    if constexpr (DC == 0)
      return run<HybridSpace<Categorical<K>>>(f);
    else if constexpr (DD == 0)
      return run<HybridSpace<Continuous<DC>>>(f);
    else if constexpr (DD == 1)
      return run<HybridSpace<Continuous<DC>, Categorical<K>>>(f);
    else
      return run<HybridSpace<Continuous<DC>, Categorical<K>, Categorical<K>>>(f);
  }
};
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hympo_learner_bench: one Hybrid MPO learner step on synthetic data"};
  Flags f;
  app.add_option("--obs", f.obs)->capture_default_str();
  app.add_option("--dc", f.dc, "continuous dims")->capture_default_str();
  app.add_option("--dd", f.dd, "discrete dims")->capture_default_str();
  app.add_option("--k", f.k, "choices per discrete dim")->capture_default_str();
  app.add_option("--batch", f.batch, "sequences per step")->capture_default_str();
  app.add_option("--seq", f.seq, "transitions per sequence")->capture_default_str();
  app.add_option("--samples", f.samples, "actions sampled per state")->capture_default_str();
  app.add_option("--policy-hidden", f.policy_hidden)->delimiter(',');
  app.add_option("--q-hidden", f.q_hidden)->delimiter(',');
  app.add_option("--threads", f.threads,
                 "threads of the learner step, the calling one included (0: the automatic count)")
      ->capture_default_str()
      ->check(CLI::Range(0, 256));
  app.add_option("--seconds", f.seconds, "timing budget")->capture_default_str();
  app.add_flag("--dynamic", f.dynamic, "the run-time-sized space (DynamicSpace): any --dc, --dd, --k");
  CLI11_PARSE(app, argc, argv);
  if (f.dynamic) return run<DynamicSpace>(f);
  // Action spaces are compile-time types: the supported (dc, dd, k) combinations.
  const auto key = std::to_string(f.dc) + "," + std::to_string(f.dd) + "," + std::to_string(f.k);
  if (key == "1,1,3") return Combo<1, 1, 3>::go(f);
  if (key == "2,2,3") return Combo<2, 2, 3>::go(f);
  if (key == "4,2,5") return Combo<4, 2, 5>::go(f);
#ifdef HYMPO_BENCH_HUMANOID
  // The paper's learner-time claim (section 5.1): a humanoid-sized space, 21 dims at 3 or 61
  // bins, natively hybrid (Categorical) and as argmax-MPO weights (Continuous<21 K>).
  if (key == "0,21,3") return run<Categoricals<21, 3>>(f);
  if (key == "0,21,61") return run<Categoricals<21, 61>>(f);
  if (key == "63,0,3") return run<HybridSpace<Continuous<63>>>(f);
  if (key == "1281,0,3") return run<HybridSpace<Continuous<1281>>>(f);
#endif
  std::fprintf(stderr,
               "error: --dc %td --dd %td --k %td is not compiled in; supported (dc,dd,k): (1,1,3) (2,2,3) (4,2,5), "
               "and in hympo_learner_bench_humanoid (0,21,3) (0,21,61) (63,0,3) (1281,0,3) "
               "(add a line above for another space)\n",
               f.dc, f.dd, f.k);
  return 2;
}
