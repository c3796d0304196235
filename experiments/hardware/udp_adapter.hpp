// SPDX-License-Identifier: Apache-2.0
// UdpAdapter: the agent's side of the robot bridge, a hympo::hw::HardwareAdapter.
//
// Every packet carries the adapter's session nonce (random, drawn when the adapter is made),
// the robot's challenge for the session (protocol.hpp: a reset is answered by a challenge
// packet until it carries the right one; the adapter adopts it and sends the reset again at
// once) and, with a key, the packet's MAC. read() returns the first state that (a) comes from the
// robot's address and port, (b) passes the checksum and, with a key, the MAC, (c) echoes this
// adapter's session nonce and challenge, (d) follows the newest command (ack >= its seq) and (e) is newer
// than the last state returned (its tick counter is larger). So a lost state or command shows up as a timeout (RobotEnv
// re-sends), and duplicated, reordered or late packets are dropped here; none reaches the task. Counters in stats() say
// what was dropped and why.
#pragma once

#include <hympo/hympo.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>
#include <random>
#include <string>

#include "protocol.hpp"
#include "udp.hpp"

namespace bridge {

struct AdapterStats {
  std::int64_t states = 0;           ///< states returned by read()
  std::int64_t bad_packets = 0;      ///< failed parse (checksum, MAC, length, empty, ...)
  std::int64_t wrong_session = 0;    ///< a well-formed state for another session nonce
  std::int64_t foreign_packets = 0;  ///< from another address or port than the robot's
  std::int64_t old_states = 0;       ///< states that followed an older command (late or reordered)
  std::int64_t repeated_states = 0;  ///< states not newer than the last returned (duplicates)
  std::int64_t reset_resends = 0;
  std::int64_t challenges = 0;  ///< challenge packets adopted (one per session opened, normally)
};

class UdpAdapter {
 public:
  /// `key`: authenticate every packet with it (the bridge must have the same key).
  UdpAdapter(std::uint16_t robot_port, hympo::Index sensor_dims, hympo::Index command_dims,
             const std::string& host = "127.0.0.1", std::optional<Key> key = std::nullopt)
      : sock_(0, host),
        robot_(UdpSocket::address(host, robot_port)),
        sensor_dims_(sensor_dims),
        command_dims_(command_dims),
        key_(key),
        session_(new_session()) {
    if (command_dims > static_cast<hympo::Index>(kMaxValues) || sensor_dims > static_cast<hympo::Index>(kMaxValues))
      throw hympo::ConfigError("UdpAdapter: at most " + std::to_string(kMaxValues) + " sensor and command values");
  }

  UdpAdapter(UdpAdapter&& o) noexcept
      : sock_(std::move(o.sock_)),
        robot_(o.robot_),
        sensor_dims_(o.sensor_dims_),
        command_dims_(o.command_dims_),
        key_(o.key_),
        session_(o.session_),
        challenge_(o.challenge_.load()),
        seq_(o.seq_.load()),
        wait_ack_(o.wait_ack_),
        last_tick_(o.last_tick_),
        stats_(o.stats_) {}

  hympo::Index sensor_dims() const { return sensor_dims_; }
  /// The adapter's own UDP port (where the robot's states arrive).
  std::uint16_t local_port() const { return sock_.port(); }
  hympo::Index command_dims() const { return command_dims_; }
  /// This adapter's session nonce (in every packet; the robot's states must echo it).
  std::uint64_t session() const { return session_; }
  /// The robot's challenge for this session (0 until the robot has sent one).
  std::uint64_t challenge() const { return challenge_.load(); }

  hympo::hw::ReadStatus reset(std::uint64_t seed, hympo::hw::Sensors& s, std::chrono::microseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    Packet p;
    p.type = Type::reset;
    p.aux = seed;
    last_tick_ = 0;
    while (std::chrono::steady_clock::now() < deadline) {
      p.seq = ++seq_;
      wait_ack_ = p.seq;
      send(p);
      // The reset's answer (ack = its seq) or, after 50 ms, the reset again (it may be lost);
      // at once when the robot answered with a challenge.
      const auto until = std::min(deadline, std::chrono::steady_clock::now() + std::chrono::milliseconds(50));
      bool challenged = false;
      if (receive_state(s, until, &challenged)) return hympo::hw::ReadStatus::ok;
      if (!challenged) ++stats_.reset_resends;
    }
    return hympo::hw::ReadStatus::timeout;
  }

  bool write(const Eigen::VectorXd& c) {
    if (c.size() != command_dims_) return false;
    Packet p;
    p.type = Type::command;
    p.seq = ++seq_;
    p.count = static_cast<std::uint16_t>(command_dims_);
    for (hympo::Index i = 0; i < command_dims_; ++i) p.values[static_cast<std::size_t>(i)] = c(i);
    wait_ack_ = p.seq;
    return send(p);
  }

  hympo::hw::ReadStatus read(hympo::hw::Sensors& s, std::chrono::microseconds timeout) {
    return receive_state(s, std::chrono::steady_clock::now() + timeout) ? hympo::hw::ReadStatus::ok
                                                                        : hympo::hw::ReadStatus::timeout;
  }

  /// Sends a stop (twice: one may be lost; the bridge also stops by itself when commands
  /// cease). Thread-safe: called from the watchdog's thread too.
  void safe_stop() noexcept {
    Packet p;
    p.type = Type::stop;
    for (int i = 0; i < 2; ++i) {
      p.seq = ++seq_;
      send(p);
    }
  }

  const AdapterStats& stats() const { return stats_; }

 private:
  static std::uint64_t new_session() {
    std::random_device rd;
    std::uint64_t s = 0;
    while (s == 0) s = (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
    return s;
  }
  bool send(Packet p) {
    p.session = session_;
    p.challenge = challenge_.load();
    std::uint8_t buf[kMaxPacket];
    const std::size_t n = encode(p, buf, key_ ? &*key_ : nullptr);
    return n > 0 && sock_.send_to(buf, n, robot_);
  }

  /// The next acceptable state before `deadline`; a challenge for this session is adopted and,
  /// when `challenged` is given, ends the wait (sets it true) so that the reset goes again.
  bool receive_state(hympo::hw::Sensors& s, std::chrono::steady_clock::time_point deadline,
                     bool* challenged = nullptr) {
    std::uint8_t buf[kMaxPacket + 16];
    Packet p;
    for (;;) {
      const auto left =
          std::chrono::duration_cast<std::chrono::microseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      sockaddr_in from{};
      const long n = sock_.receive(buf, sizeof buf, left, &from);
      if (n == UdpSocket::kNothing) continue;  // timeout: the loop re-checks the deadline
      if (n < 0) return false;
      if (!UdpSocket::same_peer(from, robot_)) {
        ++stats_.foreign_packets;
        continue;
      }
      if (parse(buf, static_cast<std::size_t>(n), p, key_ ? &*key_ : nullptr) != ParseError::ok ||
          (p.type != Type::state && p.type != Type::challenge) || (p.type == Type::state && p.count != sensor_dims_)) {
        ++stats_.bad_packets;
        continue;
      }
      if (p.type == Type::challenge) {
        if (p.session != session_ || p.challenge == 0) {
          ++stats_.wrong_session;
          continue;
        }
        challenge_.store(p.challenge);
        ++stats_.challenges;
        if (!challenged) continue;
        *challenged = true;
        return false;
      }
      if (p.session != session_ || p.challenge != challenge_.load()) {
        ++stats_.wrong_session;
        continue;
      }
      if (static_cast<std::int32_t>(p.ack - wait_ack_) < 0) {  // follows an older command (wrap-safe)
        ++stats_.old_states;
        continue;
      }
      if (p.aux <= last_tick_) {
        ++stats_.repeated_states;
        continue;
      }
      last_tick_ = p.aux;
      s.values.resize(sensor_dims_);
      for (hympo::Index i = 0; i < sensor_dims_; ++i) s.values(i) = p.values[static_cast<std::size_t>(i)];
      s.sequence = p.aux;
      s.robot_time = p.time;
      s.received = std::chrono::steady_clock::now();
      ++stats_.states;
      return true;
    }
  }

  UdpSocket sock_;
  sockaddr_in robot_;
  hympo::Index sensor_dims_, command_dims_;
  std::optional<Key> key_;
  std::uint64_t session_;
  std::atomic<std::uint64_t> challenge_{0};  // read by safe_stop() on the watchdog's thread
  std::atomic<std::uint32_t> seq_{0};
  std::uint32_t wait_ack_ = 0;
  std::uint64_t last_tick_ = 0;
  AdapterStats stats_;
};

static_assert(hympo::hw::HardwareAdapter<UdpAdapter>);

}  // namespace bridge
