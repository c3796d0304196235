/// @file realtime.hpp
/// `RealTimeLoop`: a fixed-rate loop on the steady clock. wait() sleeps until the next tick
/// (deadlines are start + k * period, so errors do not accumulate), counts an overrun when the
/// tick had already passed, and records the wake-up lateness (jitter) in a fixed histogram:
/// no allocation after construction, percentiles at any time.
///
///   hympo::hw::RealTimeLoop loop(std::chrono::milliseconds(10));   // 100 Hz
///   loop.start();
///   for (;;) { loop.wait(); read(); act(); write(); }
///   loop.stats();   // ticks, overruns, jitter mean / p50 / p99 / max in microseconds
///
/// An overrun of more than one period skips the missed ticks (the loop does not try to catch
/// up with a burst of back-to-back iterations); they are counted in `missed_ticks`.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <thread>

#include "hympo/core/error.hpp"

namespace hympo::hw {

struct LoopStats {
  std::int64_t ticks = 0;         ///< wait() calls since start()
  std::int64_t overruns = 0;      ///< ticks whose deadline had already passed
  std::int64_t missed_ticks = 0;  ///< deadlines skipped after long overruns
  double mean_jitter_us = 0;      ///< mean wake-up lateness of the ticks that slept
  double p50_jitter_us = 0, p99_jitter_us = 0, max_jitter_us = 0;
  double max_overrun_us = 0;  ///< the latest an iteration came back, past its deadline
};

class RealTimeLoop {
 public:
  using Clock = std::chrono::steady_clock;

  explicit RealTimeLoop(std::chrono::nanoseconds period) : period_(period) {
    if (period.count() <= 0) throw ConfigError("RealTimeLoop: period must be > 0");
  }

  std::chrono::nanoseconds period() const { return period_; }

  /// Starts (or restarts) the schedule: the first deadline is one period from now. Keeps the
  /// statistics (reset_stats() clears them).
  void start() {
    next_ = Clock::now() + period_;
    running_ = true;
  }

  /// Sleeps until the next deadline. Returns false (an overrun) when it had already passed.
  bool wait() {
    if (!running_) start();
    ++ticks_;
    Clock::time_point now = Clock::now();
    if (now > next_) {
      ++overruns_;
      const double late_us = std::chrono::duration<double, std::micro>(now - next_).count();
      max_overrun_us_ = std::max(max_overrun_us_, late_us);
      // Skip the deadlines that are gone; the next one is in the future.
      const auto behind = (now - next_) / period_;
      missed_ += static_cast<std::int64_t>(behind);
      next_ += period_ * (behind + 1);
      return false;
    }
    std::this_thread::sleep_until(next_);
    now = Clock::now();
    record(std::chrono::duration<double, std::micro>(now - next_).count());
    next_ += period_;
    return true;
  }

  /// Time left until the next deadline (negative when late).
  std::chrono::nanoseconds remaining() const { return next_ - Clock::now(); }

  LoopStats stats() const {
    LoopStats s;
    s.ticks = ticks_;
    s.overruns = overruns_;
    s.missed_ticks = missed_;
    s.max_overrun_us = max_overrun_us_;
    if (slept_ > 0) {
      s.mean_jitter_us = sum_us_ / static_cast<double>(slept_);
      s.max_jitter_us = max_us_;
      s.p50_jitter_us = percentile(0.50);
      s.p99_jitter_us = percentile(0.99);
    }
    return s;
  }

  void reset_stats() {
    ticks_ = overruns_ = missed_ = slept_ = 0;
    sum_us_ = max_us_ = max_overrun_us_ = 0;
    hist_.fill(0);
  }

 private:
  static constexpr int kBins = 4096;  // 1 us bins; later wake-ups go to the last bin (max is exact)

  void record(double us) {
    us = std::max(us, 0.0);
    ++slept_;
    sum_us_ += us;
    max_us_ = std::max(max_us_, us);
    ++hist_[static_cast<std::size_t>(std::min<double>(std::floor(us), kBins - 1))];
  }

  double percentile(double q) const {
    const auto want = static_cast<std::int64_t>(std::ceil(q * static_cast<double>(slept_)));
    std::int64_t seen = 0;
    for (int b = 0; b < kBins; ++b) {
      seen += hist_[static_cast<std::size_t>(b)];
      if (seen >= want) return std::min(b + 1.0, max_us_);  // upper edge of the bin (1 us resolution)
    }
    return max_us_;
  }

  std::chrono::nanoseconds period_;
  Clock::time_point next_{};
  bool running_ = false;
  std::int64_t ticks_ = 0, overruns_ = 0, missed_ = 0, slept_ = 0;
  double sum_us_ = 0, max_us_ = 0, max_overrun_us_ = 0;
  std::array<std::int64_t, kBins> hist_{};
};

}  // namespace hympo::hw
