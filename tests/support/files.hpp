// SPDX-License-Identifier: Apache-2.0
// File helpers for the tests that write and damage files: a per-process temporary directory,
// whole-file read and write.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace testfiles {

namespace fs = std::filesystem;

inline fs::path temp_dir(const std::string& tag) {
  const fs::path d = fs::temp_directory_path() / ("hympo_" + tag + "_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}
inline std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}
inline void spit(const fs::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary);
  f << s;
}

}  // namespace testfiles
