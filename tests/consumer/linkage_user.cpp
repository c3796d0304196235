// SPDX-License-Identifier: Apache-2.0
// A program that calls one function of each group that the compiled part defines once
// (include/hympo/core/linkage.hpp): the configuration checks, the checkpoint container and
// atomic write, the configuration's binary form, the CSV curve and the thread pool's set-up.
// tests/consumer/kernels_linkage.cmake compiles it header-only and with HYMPO_COMPILED_KERNELS.
#include <hympo/agent/callbacks.hpp>
#include <hympo/agent/config.hpp>
#include <hympo/agent/options.hpp>
#include <hympo/core/file.hpp>
#include <hympo/nn/thread_pool.hpp>

#include <atomic>
#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : ".";
  hympo::AgentConfig c = hympo::AgentConfig::small();
  c.validate();
  hympo::TrainOptions o;
  o.validate();

  const std::string path = dir + "/linkage.bin";
  hympo::io::Writer w;
  hympo::io::put_config(w, c);
  hympo::io::atomic_write(path, hympo::io::seal(hympo::io::Kind::checkpoint, w.data()));
  const std::string bytes = hympo::io::read_file(path);
  hympo::io::Reader r(hympo::io::unseal(bytes, hympo::io::Kind::checkpoint, path), path);
  const hympo::AgentConfig back = hympo::io::get_config(r);
  if (!hympo::first_difference(c, back).empty()) {
    std::printf("the configuration read back differs in %s\n", hympo::first_difference(c, back).c_str());
    return 1;
  }

  hympo::CsvCurve curve(dir + "/linkage.csv");
  curve.on_end(hympo::RunStatus{});

  std::atomic<int> ran{0};
  hympo::nn::ThreadPool pool(2);
  pool.run(8, [&](hympo::Index, int) { ran.fetch_add(1); });
  if (ran.load() != 8) return 2;

  c.batch_size = 0;
  try {
    c.validate();
    return 3;
  } catch (const hympo::ConfigError& e) {
    if (std::string(e.what()).find("batch_size") == std::string::npos) return 4;
  }
  std::printf("ok\n");
  return 0;
}
