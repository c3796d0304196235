/// @file watchdog.hpp
/// `Watchdog`: a thread that calls an action (a robot's safe stop) when the control loop has
/// not kicked it for longer than its timeout while armed: a learner that blocks the actor, a
/// hung driver call, a debugger stop. kick() is a lock-free store; the watchdog fires once per
/// arming and remembers it (fired()), so the control loop can end the episode when it runs
/// again.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>

#include "hympo/core/error.hpp"

namespace hympo::hw {

class Watchdog {
 public:
  using Clock = std::chrono::steady_clock;

  /// `on_timeout` runs on the watchdog's thread; it must be thread-safe (a safe stop is).
  Watchdog(std::chrono::nanoseconds timeout, std::function<void()> on_timeout)
      : timeout_(timeout), action_(std::move(on_timeout)) {
    if (timeout.count() <= 0) throw ConfigError("Watchdog: timeout must be > 0");
    thread_ = std::thread([this] { run(); });
  }
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;
  ~Watchdog() {
    {
      std::lock_guard<std::mutex> lk(m_);
      quit_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }

  /// Starts watching from now; clears fired().
  void arm() {
    kick();
    fired_.store(false);
    {
      std::lock_guard<std::mutex> lk(m_);
      armed_ = true;
    }
    cv_.notify_all();
  }
  void disarm() {
    std::lock_guard<std::mutex> lk(m_);
    armed_ = false;
  }
  void kick() { last_kick_ns_.store(now_ns(), std::memory_order_release); }

  /// Did it fire since the last arm()?
  bool fired() const { return fired_.load(); }
  /// Times it fired since construction.
  std::int64_t fire_count() const { return count_.load(); }
  /// How long the loop had been silent when it last fired.
  double last_silence_ms() const { return silence_ms_.load(); }
  std::chrono::nanoseconds timeout() const { return timeout_; }

 private:
  static std::int64_t now_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
  }

  void run() {
    std::unique_lock<std::mutex> lk(m_);
    const auto poll = std::max<std::chrono::nanoseconds>(timeout_ / 4, std::chrono::microseconds(100));
    while (!quit_) {
      if (!armed_) {
        cv_.wait(lk, [&] { return quit_ || armed_; });
        continue;
      }
      cv_.wait_for(lk, poll, [&] { return quit_; });
      if (quit_ || !armed_) continue;
      const std::int64_t silent = now_ns() - last_kick_ns_.load(std::memory_order_acquire);
      if (silent > timeout_.count()) {
        armed_ = false;
        silence_ms_.store(static_cast<double>(silent) / 1e6);
        fired_.store(true);
        ++count_;
        lk.unlock();
        action_();
        lk.lock();
      }
    }
  }

  std::chrono::nanoseconds timeout_;
  std::function<void()> action_;
  std::mutex m_;
  std::condition_variable cv_;
  bool armed_ = false, quit_ = false;
  std::atomic<std::int64_t> last_kick_ns_{0};
  std::atomic<bool> fired_{false};
  std::atomic<std::int64_t> count_{0};
  std::atomic<double> silence_ms_{0};
  std::thread thread_;
};

}  // namespace hympo::hw
