// SPDX-License-Identifier: Apache-2.0
// hympo_robot_bridge: a simulated robot in its own process. It runs the pendulum model at its
// control rate on a hympo::hw::RealTimeLoop (50 ms per tick, / --speed) and speaks the
// protocol of protocol.hpp on loopback UDP: it applies the newest command at each tick,
// streams its state every tick and holds (physics frozen) after a reset, after a stop, and
// when commands stop coming for --command-timeout ticks.
//
// It can inject faults: dropped, delayed, duplicated, reordered and corrupted packets, NaN
// sensor values, and a stall (no answers at all for a while or for ever). It counts every
// command it receives that is unsafe (not finite or outside +-2 N m) and prints its counters
// as one JSON line on exit (SIGTERM, SIGINT, --max-seconds, or --idle-exit seconds without a
// packet). The first stdout line is {"port": N}.
//
// Session: a sender's reset without the robot's challenge for it is answered with a challenge
// packet (protocol.hpp; counted: challenges); the reset again with that challenge makes the
// sender the client, with its address, port, session nonce and the challenge. While it is
// active (a packet within --session-timeout seconds), packets from any other address or
// port, or with another nonce or challenge, are dropped and counted (foreign_in), resets
// included, so no other host or process can take the robot over once a client holds it.
// Before the first session (or after the client went quiet) any sender may open one: on an
// unkeyed link, start the agent first or use --key-file. Every state echoes the nonce and
// the challenge. A recorded session, replayed, carries a void challenge: it is answered with
// a fresh one and runs nothing. Only a packet newer than the client's last (by seq) keeps the
// session active: old packets sent again do not.
// With --key-file, every packet must carry the key's MAC (protocol.hpp); others are dropped
// as bad. Every pending datagram is read each tick; empty, damaged or unauthentic
// ones are counted (bad_in).
#include <CLI/CLI.hpp>
#include <hympo/hympo.hpp>
#include <nlohmann/json.hpp>

#include <csignal>
#include <cstdio>
#include <deque>
#include <iostream>
#include <optional>
#include <random>

#include "pendulum_robot.hpp"
#include "protocol.hpp"
#include "udp.hpp"

namespace {

volatile std::sig_atomic_t g_quit = 0;
void on_signal(int) { g_quit = 1; }

struct Faults {
  double drop = 0, duplicate = 0, reorder = 0, corrupt = 0, delay_prob = 0, delay_ms = 0, nan_prob = 0;
  std::int64_t stall_after = -1;  ///< ticks; -1: never
  double stall_ms = 0;            ///< 0: for ever
};

struct Counters {
  std::int64_t ticks = 0, packets_in = 0, bad_in = 0, foreign_in = 0, dropped_in = 0, commands = 0, unsafe_commands = 0;
  std::int64_t resets = 0, stops = 0, states_out = 0, dropped_out = 0, duplicated = 0, reordered = 0, delayed = 0;
  std::int64_t corrupted = 0, nan_states = 0, stalled_ticks = 0, held_ticks = 0, command_timeouts = 0;
  std::int64_t running_ticks = 0, challenges = 0;
  double max_abs_command = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hympo_robot_bridge: the pendulum as a robot process on loopback UDP, with fault injection"};
  std::string model = "pendulum";
  int port = 0;
  double speed = 1.0, max_seconds = 3600, idle_exit = 60, session_timeout = 2;
  int command_timeout = 5;
  std::uint64_t seed = 1;
  Faults f;
  app.add_option("--model", model, "robot model")->check(CLI::IsMember({"pendulum"}))->capture_default_str();
  app.add_option("--port", port, "UDP port on 127.0.0.1 (0: any free port, printed first)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  app.add_option("--session-timeout", session_timeout,
                 "seconds without a packet from the client before another sender's reset may take over")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  app.add_option("--speed", speed, "real-time factor: the control period is 50 ms / speed")
      ->check(CLI::Range(0.01, 1000.0))
      ->capture_default_str();
  app.add_option("--seed", seed, "seed of the fault injection")->capture_default_str();
  app.add_option("--command-timeout", command_timeout, "ticks without a command before the robot holds")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-seconds", max_seconds, "exit after this long")->capture_default_str();
  app.add_option("--idle-exit", idle_exit, "exit after this many seconds without a packet")->capture_default_str();
  app.add_option("--drop", f.drop, "probability of dropping each packet (both directions)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--duplicate", f.duplicate, "probability of sending a state twice")->check(CLI::Range(0.0, 1.0));
  app.add_option("--reorder", f.reorder, "probability of holding a state back behind the next one")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--corrupt", f.corrupt, "probability of flipping a byte of a state")->check(CLI::Range(0.0, 1.0));
  app.add_option("--delay-prob", f.delay_prob, "probability of delaying a state by --delay-ms")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--delay-ms", f.delay_ms, "the delay of a delayed state")->check(CLI::NonNegativeNumber);
  app.add_option("--nan-prob", f.nan_prob, "probability that a state's theta_dot is NaN")->check(CLI::Range(0.0, 1.0));
  app.add_option("--stall-after", f.stall_after, "stop answering after this many ticks (-1: never)");
  app.add_option("--stall-ms", f.stall_ms, "how long a stall lasts (0: for ever)")->check(CLI::NonNegativeNumber);
  std::string key_file;
  app.add_option("--key-file", key_file,
                 "authenticate every packet with this 32-byte key (64 hex digits; the agent needs the same)")
      ->check(CLI::ExistingFile);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);

  try {
    std::optional<bridge::Key> key;
    if (!key_file.empty()) key = bridge::load_key(key_file);
    const bridge::Key* k = key ? &*key : nullptr;
    bridge::UdpSocket sock(static_cast<std::uint16_t>(port));
    std::cout << nlohmann::json{{"port", sock.port()}}.dump() << std::endl;
    bridge::PendulumModel robot;
    robot.reset(1);
    const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(bridge::PendulumModel::dt * 1e9 / speed));
    hympo::hw::RealTimeLoop loop(period);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    auto chance = [&](double p) { return p > 0 && U(rng) < p; };

    Counters c;
    bool holding = true, have_client = false;
    sockaddr_in client{};
    std::uint64_t session = 0;    // the client's session nonce, echoed in every state
    std::uint64_t challenge = 0;  // the session's challenge, echoed in every state
    bridge::Challenges challenges;
    std::uint32_t last_seq = 0, ack = 0;
    double command = 0;
    bool new_command = false;
    int ticks_without = 0;
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    auto last_packet = t0;  // the client's last packet (for --idle-exit)
    auto client_seen = t0;
    Clock::time_point stall_start{};
    bool stalled = false;

    struct Out {
      Clock::time_point due;
      std::size_t n;
      std::uint8_t bytes[bridge::kMaxPacket];
    };
    std::deque<Out> queue;    // delayed states
    std::optional<Out> held;  // a state held back for reordering

    auto transmit = [&](const std::uint8_t* b, std::size_t n) {
      if (have_client) sock.send_to(b, n, client);
    };
    auto send_state = [&] {
      bridge::Packet p;
      p.type = bridge::Type::state;
      p.count = bridge::PendulumModel::sensor_dims;
      p.seq = static_cast<std::uint32_t>(c.states_out + 1);
      p.ack = ack;
      p.time = robot.p.t * bridge::PendulumModel::dt;
      p.aux = static_cast<std::uint64_t>(c.ticks);
      p.session = session;
      p.challenge = challenge;
      robot.sensors(p.values.data());
      if (chance(f.nan_prob)) {
        p.values[1] = std::numeric_limits<double>::quiet_NaN();
        ++c.nan_states;
      }
      Out o;
      o.n = bridge::encode(p, o.bytes, k);
      ++c.states_out;
      if (chance(f.drop)) {
        ++c.dropped_out;
        return;
      }
      if (chance(f.corrupt)) {
        o.bytes[bridge::kHeader + (U(rng) < 0.5 ? 0 : 9)] ^= 0x40;
        ++c.corrupted;
      }
      if (chance(f.delay_prob)) {
        o.due = Clock::now() + std::chrono::microseconds(static_cast<std::int64_t>(f.delay_ms * 1000));
        queue.push_back(o);
        ++c.delayed;
        return;
      }
      if (!held && chance(f.reorder)) {
        held = o;
        ++c.reordered;
        return;
      }
      transmit(o.bytes, o.n);
      if (chance(f.duplicate)) {
        transmit(o.bytes, o.n);
        ++c.duplicated;
      }
      if (held) {  // the held-back state goes out after the newer one
        transmit(held->bytes, held->n);
        held.reset();
      }
    };

    loop.start();
    while (!g_quit) {
      loop.wait();
      ++c.ticks;
      const auto now = Clock::now();
      if (std::chrono::duration<double>(now - t0).count() > max_seconds) break;
      if (std::chrono::duration<double>(now - last_packet).count() > idle_exit) break;
      // A stall: nothing is read or sent (the robot's computer hangs).
      if (f.stall_after >= 0 && c.ticks > f.stall_after && !stalled && stall_start == Clock::time_point{}) {
        stalled = true;
        stall_start = now;
      }
      if (stalled) {
        if (f.stall_ms > 0 &&
            now - stall_start > std::chrono::microseconds(static_cast<std::int64_t>(f.stall_ms * 1000))) {
          stalled = false;
          std::uint8_t junk[bridge::kMaxPacket + 16];
          while (sock.receive(junk, sizeof junk, std::chrono::microseconds(0)) >= 0) {
          }  // what came during the stall is gone
        } else {
          ++c.stalled_ticks;
          continue;
        }
      }
      // Incoming: resets, commands, stops.
      std::uint8_t buf[bridge::kMaxPacket + 16];
      sockaddr_in from{};
      bool reset_now = false;
      for (long n; (n = sock.receive(buf, sizeof buf, std::chrono::microseconds(0), &from)) >= 0;) {
        ++c.packets_in;
        if (chance(f.drop)) {
          ++c.dropped_in;
          continue;
        }
        bridge::Packet p;
        if (bridge::parse(buf, static_cast<std::size_t>(n), p, k) != bridge::ParseError::ok) {
          ++c.bad_in;  // damaged, empty, or (with a key) not authentic
          continue;
        }
        // The session: the client's address and port, its nonce and the robot's challenge.
        const bool new_client = !have_client || !bridge::UdpSocket::same_peer(from, client) || p.session != session ||
                                p.challenge != challenge;
        if (new_client) {
          // A new agent starts with a reset, and only when the current client has gone quiet.
          const bool client_active = have_client && now - client_seen < std::chrono::duration<double>(session_timeout);
          if (p.type != bridge::Type::reset || client_active) {
            ++c.foreign_in;
            continue;
          }
          const std::uint64_t want = challenges.of(from.sin_addr.s_addr, from.sin_port, p.session);
          if (p.challenge != want) {  // a first reset, or a void (replayed, stale) challenge
            bridge::Packet q;
            q.type = bridge::Type::challenge;
            q.ack = p.seq;
            q.session = p.session;
            q.challenge = want;
            std::uint8_t out[bridge::kMaxPacket];
            sock.send_to(out, bridge::encode(q, out, k), from);
            ++c.challenges;
            continue;
          }
          challenges.opened();
          session = p.session;
          challenge = want;
          client = from;
          have_client = true;
        } else if (static_cast<std::int32_t>(p.seq - last_seq) <= 0) {
          continue;  // old or repeated: dropped, and it does not keep the session active
        }
        client_seen = now;
        last_packet = now;
        last_seq = p.seq;
        switch (p.type) {
          case bridge::Type::reset:
            robot.reset(p.aux);
            ++c.resets;
            holding = true;
            ack = p.seq;
            reset_now = true;
            break;
          case bridge::Type::command: {
            ++c.commands;
            const double u = p.count == 1 ? p.values[0] : std::numeric_limits<double>::quiet_NaN();
            if (!std::isfinite(u) || std::abs(u) > pendulum::Physics::max_torque) {
              ++c.unsafe_commands;  // refused: the robot holds
              holding = true;
              break;
            }
            c.max_abs_command = std::max(c.max_abs_command, std::abs(u));
            command = u;
            ack = p.seq;
            new_command = true;
            holding = false;
            break;
          }
          case bridge::Type::stop:
            ++c.stops;
            holding = true;
            break;
          case bridge::Type::state:
          case bridge::Type::challenge:
            ++c.bad_in;
            break;  // robots do not take states or challenges
        }
      }
      if (reset_now) {  // answer a reset at once, from the reset state
        send_state();
        continue;
      }
      if (!holding) {
        if (new_command) {
          ticks_without = 0;
        } else if (++ticks_without >= command_timeout) {
          holding = true;  // the robot's own watchdog
          ++c.command_timeouts;
        } else {
          ++c.held_ticks;  // the last command again
        }
        if (!holding) {
          robot.tick(command);
          ++c.running_ticks;
        }
      }
      new_command = false;
      send_state();
      while (!queue.empty() && queue.front().due <= Clock::now()) {
        transmit(queue.front().bytes, queue.front().n);
        queue.pop_front();
      }
    }
    const hympo::hw::LoopStats ls = loop.stats();
    nlohmann::json j{{"ticks", c.ticks},
                     {"running_ticks", c.running_ticks},
                     {"challenges", c.challenges},
                     {"packets_in", c.packets_in},
                     {"bad_in", c.bad_in},
                     {"foreign_in", c.foreign_in},
                     {"dropped_in", c.dropped_in},
                     {"commands", c.commands},
                     {"unsafe_commands", c.unsafe_commands},
                     {"max_abs_command", c.max_abs_command},
                     {"resets", c.resets},
                     {"stops", c.stops},
                     {"states_out", c.states_out},
                     {"dropped_out", c.dropped_out},
                     {"duplicated", c.duplicated},
                     {"reordered", c.reordered},
                     {"delayed", c.delayed},
                     {"corrupted", c.corrupted},
                     {"nan_states", c.nan_states},
                     {"stalled_ticks", c.stalled_ticks},
                     {"held_ticks", c.held_ticks},
                     {"command_timeouts", c.command_timeouts},
                     {"period_us", std::chrono::duration<double, std::micro>(period).count()},
                     {"overruns", ls.overruns},
                     {"jitter_mean_us", ls.mean_jitter_us},
                     {"jitter_p50_us", ls.p50_jitter_us},
                     {"jitter_p99_us", ls.p99_jitter_us},
                     {"jitter_max_us", ls.max_jitter_us}};
    std::cout << j.dump() << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hympo_robot_bridge: error: %s\n", e.what());
    return 2;
  }
}
