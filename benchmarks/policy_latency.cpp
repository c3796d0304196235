// SPDX-License-Identifier: Apache-2.0
// hympo_policy_latency: the time PolicyRunner::act and ::sample take per action, one
// observation at a time (what a robot's control loop pays), for the small preset (64-64) and
// the paper's policy (200-200-200, layer norm + tanh first), over observation sizes of the
// example tasks. Prints p50 / p99 / max in microseconds per configuration and one JSON line.
#include <CLI/CLI.hpp>
#include <hympo/hympo.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

namespace {

using Space = hympo::HybridSpace<hympo::Continuous<4>, hympo::Categorical<2>>;  // the lift task's shape

struct Figures {
  double p50, p99, max, mean;
};

Figures measure(hympo::PolicyRunner<Space>& runner, bool sample, int calls) {
  hympo::Rng rng(1);
  hympo::VectorX obs = hympo::VectorX::Random(runner.observation_dims());
  std::vector<double> us(static_cast<std::size_t>(calls));
  float sink = 0;
  for (int i = 0; i < calls; ++i) {
    obs(0) = static_cast<float>(i % 100) * 0.01f;
    const auto t0 = std::chrono::steady_clock::now();
    const auto& a = sample ? runner.sample(obs, rng) : runner.act(obs);
    const auto t1 = std::chrono::steady_clock::now();
    sink += a.continuous(0);
    us[static_cast<std::size_t>(i)] = std::chrono::duration<double, std::micro>(t1 - t0).count();
  }
  if (sink == 12345.f) std::puts("");  // keep the work
  double mean = 0;
  for (double v : us) mean += v;
  mean /= calls;
  std::sort(us.begin(), us.end());
  auto pct = [&](double q) {
    return us[std::min(us.size() - 1, static_cast<std::size_t>(q * static_cast<double>(us.size())))];
  };
  return {pct(0.5), pct(0.99), us.back(), mean};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hympo_policy_latency: PolicyRunner latency per action"};
  int calls = 20000;
  app.add_option("--calls", calls, "actions per configuration")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  std::string json = "{\"calls\":" + std::to_string(calls) + ",\"results\":[";
  bool first = true;
  for (const auto& [name, hidden] :
       {std::pair<std::string, std::vector<hympo::Index>>{"small 64-64", {64, 64}},
        std::pair<std::string, std::vector<hympo::Index>>{"paper 200-200-200", {200, 200, 200}}}) {
    for (int obs : {3, 24, 64}) {
      hympo::PolicyConfig pc;
      pc.hidden = hidden;
      hympo::PolicyNetwork<Space> net(obs, pc);
      hympo::Rng init(1);
      net.init(init);
      hympo::EnvSpec spec;
      spec.name = "bench";
      spec.observation_dims = obs;
      spec.action_low = hympo::VectorX::Constant(4, -1.0f);
      spec.action_high = hympo::VectorX::Constant(4, 1.0f);
      hympo::PolicyRunner<Space> runner(net, spec);
      for (bool sample : {false, true}) {
        measure(runner, sample, 1000);  // warm caches
        const Figures f = measure(runner, sample, calls);
        std::printf("%-18s obs %3d  %-6s  p50 %7.2f us  p99 %7.2f us  max %8.2f us  mean %7.2f us\n", name.c_str(), obs,
                    sample ? "sample" : "mode", f.p50, f.p99, f.max, f.mean);
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "%s{\"net\":\"%s\",\"obs\":%d,\"mode\":\"%s\",\"p50_us\":%.3f,\"p99_us\":%.3f,\"max_us\":%.3f}",
                      first ? "" : ",", name.c_str(), obs, sample ? "sample" : "mode", f.p50, f.p99, f.max);
        json += buf;
        first = false;
      }
    }
  }
  std::cout << json << "]}" << std::endl;
  return 0;
}
