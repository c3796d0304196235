/// @file rng.hpp
/// `Rng`: a seeded, splittable, platform-independent random number generator (xoshiro256**
/// seeded through SplitMix64). The standard library's distributions are implementation-defined,
/// so hympo draws uniforms, normals and integers with its own code: the same seed gives the same
/// numbers with g++ and clang, on every platform.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace hympo {

/// Everything that determines an Rng's future output (for checkpoints).
struct RngState {
  std::array<std::uint64_t, 4> s{};
  double spare = 0.0;
  bool has_spare = false;
  friend bool operator==(const RngState&, const RngState&) = default;
};

class Rng {
  __extension__ using U128 = unsigned __int128;  // __extension__: no -Wpedantic warning

 public:
  /// A generator for `seed`; `stream` selects an independent sequence for the same seed
  /// (e.g. 0 for acting, 1 for evaluation).
  explicit Rng(std::uint64_t seed = 0, std::uint64_t stream = 0) { reseed(seed, stream); }

  void reseed(std::uint64_t seed, std::uint64_t stream = 0) {
    std::uint64_t x = seed ^ (0x9E3779B97F4A7C15ull * (stream + 1));
    for (auto& w : state_.s) w = splitmix64(x);
    state_.has_spare = false;
    state_.spare = 0.0;
  }

  /// A new generator whose sequence is independent of this one's; advances this generator.
  Rng split() {
    const std::uint64_t a = next_u64();
    const std::uint64_t b = next_u64();
    return Rng(a, b);
  }

  /// 64 uniformly random bits.
  std::uint64_t next_u64() {
    auto& s = state_.s;
    const std::uint64_t result = rotl(s[1] * 5, 7) * 9;
    const std::uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
  }

  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  /// Uniform integer in [0, n), unbiased (Lemire's multiply-and-reject); n must be > 0.
  std::uint64_t uniform_int(std::uint64_t n) {
    U128 m = static_cast<U128>(next_u64()) * n;
    auto low = static_cast<std::uint64_t>(m);
    if (low < n) {
      const std::uint64_t threshold = (0 - n) % n;
      while (low < threshold) {
        m = static_cast<U128>(next_u64()) * n;
        low = static_cast<std::uint64_t>(m);
      }
    }
    return static_cast<std::uint64_t>(m >> 64);
  }

  /// Standard normal (Box-Muller; the second value of each pair is kept for the next call).
  double normal() {
    if (state_.has_spare) {
      state_.has_spare = false;
      return state_.spare;
    }
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * std::numbers::pi * u2;
    state_.spare = r * std::sin(a);
    state_.has_spare = true;
    return r * std::cos(a);
  }

  const RngState& state() const { return state_; }
  void set_state(const RngState& st) { state_ = st; }

  friend bool operator==(const Rng& a, const Rng& b) { return a.state_ == b.state_; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

  RngState state_;
};

}  // namespace hympo
