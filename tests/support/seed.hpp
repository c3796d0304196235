// SPDX-License-Identifier: Apache-2.0
// Random streams for tests that hold for any draw (properties, finite differences): seeded from
// Catch2's --rng-seed (1 by default, main.cpp) and a per-use salt. Tests whose tolerance was
// worked out for one particular draw keep their literal seed.
#pragma once

#include <catch2/catch.hpp>
#include <hympo/core/rng.hpp>

#include <cstdint>

namespace hympo_test {

inline hympo::Rng test_rng(std::uint64_t salt) {
  return hympo::Rng(static_cast<std::uint64_t>(Catch::rngSeed()) * 0x9e3779b97f4a7c15ull + salt);
}

}  // namespace hympo_test
