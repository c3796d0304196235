// SPDX-License-Identifier: Apache-2.0
// CLI11 validators the programs share (included only by files that parse flags).
#pragma once

#include <cstdint>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>
#include <hympo/core/error.hpp>

namespace hympo_examples {

/// The one seed rule: a non-negative integer from 0 to 2^64 - 1, digits only (CLI11 would
/// read "-1" into a uint64 as 2^64 - 1). What is wrong with `s`, or "" when it is a seed.
inline std::string seed_error(const std::string& s, std::uint64_t* value = nullptr) {
  std::size_t used = 0;
  unsigned long long v = 0;
  if (!s.empty() && s.find_first_not_of("0123456789") == std::string::npos) {
    try {
      v = std::stoull(s, &used);
    } catch (const std::exception&) {  // beyond 2^64 - 1
      used = 0;
    }
  }
  if (used == 0 || used != s.size()) return "a seed is a non-negative integer (0 to 2^64 - 1), not \"" + s + "\"";
  if (value) *value = v;
  return {};
}

/// The seed in `s`, or a hympo::ConfigError that starts with `who`.
inline std::uint64_t parse_seed(const std::string& s, const std::string& who) {
  std::uint64_t v = 0;
  const std::string e = seed_error(s, &v);
  if (!e.empty()) throw hympo::ConfigError(who + ": " + e);
  return v;
}

/// The same rule as a CLI11 validator (CLI11 puts the option's name in front).
inline CLI::Validator seed_check() {
  return CLI::Validator([](std::string& s) { return seed_error(s); }, "SEED");
}

}  // namespace hympo_examples
