// SPDX-License-Identifier: Apache-2.0
// Catch2's main for every test executable, seeded: --rng-seed N (or "time") is honoured, and
// without it the seed is 1, so every run is reproducible. Tests that do not depend on one
// particular draw take their random streams from test_rng() (seed.hpp), which follows it.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <cstring>
#include <string>
#include <vector>

int main(int argc, char* argv[]) {
  std::vector<char*> args(argv, argv + argc);
  bool has_seed = false;
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], "--rng-seed", 10) == 0) has_seed = true;
  static char flag[] = "--rng-seed", one[] = "1";
  if (!has_seed) {
    args.push_back(flag);
    args.push_back(one);
  }
  Catch::Session session;
  const int rc = session.applyCommandLine(static_cast<int>(args.size()), args.data());
  if (rc != 0) return rc;
  return session.run();
}
