// SPDX-License-Identifier: Apache-2.0
// CLI11 validators the programs share (included only by files that parse flags).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace hympo_examples {

/// A seed is a non-negative integer: CLI11 would otherwise read "-1" into a uint64 as 2^64 - 1.
inline CLI::Validator seed_check() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos)
          return "a seed is a non-negative integer (0 to 2^64 - 1), not \"" + s + "\"";
        return {};
      },
      "SEED");
}

}  // namespace hympo_examples
