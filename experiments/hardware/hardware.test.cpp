// SPDX-License-Identifier: Apache-2.0
// The UDP robot bridge end to end: the protocol rejects every damaged packet, and for each
// fault the bridge can inject, an episode through RobotEnv<UdpAdapter, PendulumTask> either
// completes (the fault was recovered) or ends in a safe stop with a report naming the fault;
// the bridge never receives an unsafe command and nothing corrupt reaches an agent's replay.
// Each test starts its own bridge process (HYMPO_BRIDGE_EXE) at 10x real time.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "forgery.hpp"
#include "pendulum_robot.hpp"
#include "protocol.hpp"
#include "spawn.hpp"
#include "udp_adapter.hpp"

using namespace bridge;
using Env = hympo::hw::RobotEnv<UdpAdapter, PendulumTask>;

namespace {

constexpr double kSpeed = 10;  // 5 ms control period

struct Rig {
  BridgeProcess process;
  Env env;
  Rig(std::vector<std::string> faults, hympo::hw::RobotEnvConfig cfg = config(), std::optional<Key> key = {})
      : process(HYMPO_BRIDGE_EXE, with_speed(std::move(faults))),
        env(UdpAdapter(static_cast<std::uint16_t>(process.port()), 3, 1, "127.0.0.1", key), task(), cfg) {}
  static hympo::hw::RobotEnvConfig config() {
    hympo::hw::RobotEnvConfig c;
    c.pace = false;
    c.read_retries = 3;
    c.watchdog_timeout = std::chrono::seconds(2);
    return c;
  }
  static PendulumTask task() {
    PendulumTask t;
    t.speed = kSpeed;
    return t;
  }
  static std::vector<std::string> with_speed(std::vector<std::string> a) {
    a.insert(a.begin(), {"--speed", std::to_string(kSpeed), "--idle-exit", "20", "--max-seconds", "120"});
    return a;
  }
};

/// A swing-up-ish controller: push along the velocity.
hympo::Action<PendulumTask::action_space> policy(const hympo::TimeStep& ts) {
  hympo::Action<PendulumTask::action_space> a;
  a.continuous(0) = ts.observation(2) >= 0 ? 1.5f : -1.5f;
  return a;
}

struct Outcome {
  int completed = 0, aborted = 0;
  std::vector<std::string> reports;
  bool observations_finite = true;
};

/// Runs `episodes` episode attempts; each ends complete or aborted (with its report).
Outcome run(Env& env, int episodes, std::uint64_t seed = 1) {
  Outcome o;
  hympo::Rng rng(seed);
  for (int e = 0; e < episodes; ++e) {
    try {
      hympo::TimeStep ts = env.reset(rng);
      while (!ts.last()) {
        ts = env.step(policy(ts));
        o.observations_finite = o.observations_finite && ts.observation.allFinite() && std::isfinite(ts.reward);
      }
      ++o.completed;
    } catch (const hympo::EpisodeAborted& ex) {
      ++o.aborted;
      o.reports.push_back(ex.what());
    }
  }
  return o;
}

bool all_contain(const std::vector<std::string>& v, const std::string& what) {
  for (const auto& s : v)
    if (s.find(what) == std::string::npos) return false;
  return true;
}

/// Stops and joins a helper thread on every way out of a test: when a check throws (a
/// timeout on a loaded machine), the test fails with its message instead of std::terminate
/// on a joinable thread.
struct JoinOnExit {
  std::atomic<bool>& stop;
  std::thread& t;
  ~JoinOnExit() {
    stop = true;
    if (t.joinable()) t.join();
  }
};

void check_bridge_saw_only_safe_commands(const nlohmann::json& b) {
  REQUIRE(b.contains("unsafe_commands"));
  CHECK(b["unsafe_commands"].get<long>() == 0);
  CHECK(b["max_abs_command"].get<double>() <= 2.0);
}

}  // namespace

TEST_CASE("protocol: round trip, and every damaged packet is rejected", "[hardware][protocol]") {
  Packet p;
  p.type = Type::state;
  p.count = 3;
  p.seq = 77;
  p.ack = 76;
  p.time = 1.25;
  p.aux = 1234567890123ull;
  p.challenge = 0xfeedfacecafebeefull;
  p.values[0] = 0.5;
  p.values[1] = -8.0;
  p.values[2] = std::nan("");
  std::uint8_t buf[kMaxPacket];
  const std::size_t n = encode(p, buf);
  REQUIRE(n == kHeader + 3 * 8 + 4);
  Packet q;
  REQUIRE(parse(buf, n, q) == ParseError::ok);
  CHECK(q.seq == 77);
  CHECK(q.ack == 76);
  CHECK(q.aux == p.aux);
  CHECK(q.challenge == p.challenge);
  CHECK(q.values[1] == -8.0);
  CHECK(std::isnan(q.values[2]));
  for (std::size_t len = 0; len < n; ++len) CHECK(parse(buf, len, q) != ParseError::ok);  // every truncation
  int undetected = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (int bit = 0; bit < 8; ++bit) {  // every single-bit error (CRC-32 detects all of them)
      buf[i] ^= static_cast<std::uint8_t>(1 << bit);
      undetected += parse(buf, n, q) == ParseError::ok;
      buf[i] ^= static_cast<std::uint8_t>(1 << bit);
    }
  CHECK(undetected == 0);
  buf[4] = 2;  // the previous protocol version (no challenge field)
  CHECK(parse(buf, n, q) == ParseError::bad_version);
  // CRC-32 check value of "123456789" (IEEE 802.3): 0xCBF43926.
  const std::uint8_t digits[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  CHECK(crc32(digits, 9) == 0xCBF43926u);
}

TEST_CASE("bridge: clean episodes complete and the robot is stopped after each", "[hardware][bridge]") {
  Rig rig({});
  const Outcome o = run(rig.env, 2);
  CHECK(o.completed == 2);
  CHECK(o.observations_finite);
  CHECK(rig.env.stats().steps == 400);
  const nlohmann::json b = rig.process.stop();
  check_bridge_saw_only_safe_commands(b);
  CHECK(b["stops"].get<long>() >= 2);
  CHECK(b["commands"].get<long>() == 400 + rig.env.stats().resends);
}

TEST_CASE("bridge faults: duplicated, reordered and corrupted states are dropped by the adapter",
          "[hardware][bridge][fault]") {
  Rig rig({"--duplicate", "0.3", "--reorder", "0.3", "--corrupt", "0.1", "--seed", "3"});
  const Outcome o = run(rig.env, 2);
  // A dropped corrupt state is a lost reply: recovered by a re-send, or (rarely) a read timeout.
  CHECK(o.completed + o.aborted == 2);
  CHECK(all_contain(o.reports, "read timeout"));
  CHECK(o.observations_finite);
  const AdapterStats& a = rig.env.adapter().stats();
  CHECK(a.bad_packets > 0);                     // corrupt ones
  CHECK(a.old_states + a.repeated_states > 0);  // duplicates and reordered ones
  const nlohmann::json b = rig.process.stop();
  check_bridge_saw_only_safe_commands(b);
  CHECK(b["corrupted"].get<long>() > 0);
  CHECK(b["duplicated"].get<long>() > 0);
  CHECK(b["reordered"].get<long>() > 0);
}

TEST_CASE("bridge faults: dropped and delayed packets are recovered by re-sending", "[hardware][bridge][fault]") {
  Rig rig({"--drop", "0.05", "--delay-prob", "0.05", "--delay-ms", "30", "--seed", "4"});
  const Outcome o = run(rig.env, 2);
  CHECK(o.completed + o.aborted == 2);
  CHECK(all_contain(o.reports, "read timeout"));  // the only way these faults may end an episode
  CHECK(o.completed >= 1);
  CHECK(rig.env.stats().resends > 0);
  CHECK(o.observations_finite);
  const nlohmann::json b = rig.process.stop();
  check_bridge_saw_only_safe_commands(b);
  CHECK(b["dropped_in"].get<long>() + b["dropped_out"].get<long>() > 0);
  CHECK(b["delayed"].get<long>() > 0);
}

TEST_CASE("bridge faults: a NaN sensor stops the robot and aborts the episode - the next one runs",
          "[hardware][bridge][fault]") {
  Rig rig({"--nan-prob", "0.01", "--seed", "5"});
  const Outcome o = run(rig.env, 4);
  CHECK(o.aborted >= 1);
  CHECK(all_contain(o.reports, "sensor not finite: channel 1 (theta_dot)"));
  CHECK(o.observations_finite);  // the NaN never left RobotEnv
  REQUIRE_FALSE(rig.env.faults().empty());
  CHECK(rig.env.faults()[0].report.fault == hympo::hw::Fault::sensor_not_finite);
  const nlohmann::json b = rig.process.stop();
  check_bridge_saw_only_safe_commands(b);
  CHECK(b["stops"].get<long>() >= o.aborted);
}

TEST_CASE("bridge faults: an agent trains through NaN sensors - replay holds only good data",
          "[hardware][bridge][fault][agent]") {
  Rig rig({"--nan-prob", "0.005", "--seed", "6"});
  hympo::AgentConfig c = hympo::AgentConfig::small();
  c.policy.hidden = {16, 16};
  c.critic.hidden = {16, 16};
  c.batch_size = 8;
  c.warmup_steps = 100;
  c.replay.capacity = 5000;
  hympo::TrainOptions quiet;
  quiet.progress_seconds = 0;
  hympo::Agent<Env> agent(rig.env.spec(), c, 2, quiet);
  const hympo::TrainResult r = agent.train(rig.env, 600);
  CHECK(r.env_steps == 600);
  CHECK(r.aborted_episodes >= 1);
  CHECK_THAT(r.last_abort, Catch::Contains("sensor not finite"));
  hympo::SequenceBatch<PendulumTask::action_space> batch;
  hympo::Rng rng(1);
  bool finite = true;
  for (int i = 0; i < 50; ++i) {
    agent.replay().sample(rng, 16, batch);
    finite = finite && batch.observations.allFinite() && batch.rewards.allFinite();
  }
  CHECK(finite);
  check_bridge_saw_only_safe_commands(rig.process.stop());
}

TEST_CASE("bridge faults: a robot that stalls for ever ends in a safe stop and HardwareError",
          "[hardware][bridge][fault]") {
  hympo::hw::RobotEnvConfig cfg = Rig::config();
  cfg.reset_timeout = std::chrono::milliseconds(300);
  Rig rig({"--stall-after", "100"}, cfg);
  hympo::Rng rng(1);
  std::string report;
  try {
    hympo::TimeStep ts = rig.env.reset(rng);
    while (!ts.last()) ts = rig.env.step(policy(ts));
  } catch (const hympo::EpisodeAborted& e) {
    report = e.what();
  }
  CHECK_THAT(report, Catch::Contains("read timeout"));
  CHECK_THROWS_WITH(rig.env.reset(rng), Catch::Contains("did not complete a reset"));
  check_bridge_saw_only_safe_commands(rig.process.stop());
}

TEST_CASE("bridge faults: a stall that ends is an aborted episode, then training goes on",
          "[hardware][bridge][fault]") {
  Rig rig({"--stall-after", "100", "--stall-ms", "300"});
  const Outcome o = run(rig.env, 2);
  CHECK(o.aborted == 1);
  CHECK(all_contain(o.reports, "read timeout"));
  CHECK(o.completed == 1);  // the reset after the stall succeeds
  check_bridge_saw_only_safe_commands(rig.process.stop());
}

TEST_CASE("bridge: a command outside the limits is refused before it is sent", "[hardware][bridge][fault]") {
  Rig rig({});
  hympo::Rng rng(1);
  rig.env.reset(rng);
  hympo::Action<PendulumTask::action_space> a;
  a.continuous(0) = 1.0f;
  rig.env.step(a);
  a.continuous(0) = 5.0f;  // beyond +-2 N m
  CHECK_THROWS_WITH(rig.env.step(a), Catch::Contains("command limit"));
  a.continuous(0) = std::nanf("");
  rig.env.reset(rng);
  CHECK_THROWS_WITH(rig.env.step(a), Catch::Contains("command not finite"));
  const nlohmann::json b = rig.process.stop();
  check_bridge_saw_only_safe_commands(b);
  CHECK(b["commands"].get<long>() == 1 + rig.env.stats().resends);  // only the good one (and its re-sends)
}

TEST_CASE("bridge: a flood of empty datagrams, forged resets and forged states leaves the session alone",
          "[hardware][bridge][security]") {
  Rig rig({});
  // The claim is about a session that exists: the first reset the bridge hears names its
  // client (bridge.cpp), so on an unkeyed link a stranger who speaks before the agent's first
  // reset gets the robot; the key (next tests) is what closes that window. The agent's first
  // reset goes out before the flood starts. Started together, the flooder's first reset won
  // the race once in a CI run on a loaded machine, and the agent then timed out.
  hympo::Rng first_rng(2);
  rig.env.reset(first_rng);
  // Another sender on the host (its own socket and port): 1000 empty datagrams a second to
  // the bridge, and every 10 ms a well-formed reset to the bridge and a well-formed state with
  // a far-future tick counter to the adapter.
  std::atomic<bool> stop{false};
  std::atomic<long> sent{0};
  std::thread flooder([&] {
    UdpSocket s(0);
    const sockaddr_in robot = UdpSocket::address("127.0.0.1", static_cast<std::uint16_t>(rig.process.port()));
    const sockaddr_in agent = UdpSocket::address("127.0.0.1", rig.env.adapter().local_port());
    std::uint8_t buf[kMaxPacket];
    for (std::uint32_t i = 0; !stop; ++i) {
      s.send_to(buf, 0, robot);
      if (i % 10 == 0) {
        s.send_to(buf, encode(forged_reset(i), buf), robot);
        s.send_to(buf, encode(forged_state(i), buf), agent);
      }
      sent += 1;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
  const JoinOnExit join_on_exit{stop, flooder};
  const Outcome o = run(rig.env, 3);
  stop = true;
  flooder.join();
  CHECK(o.completed == 3);
  CHECK(o.aborted == 0);
  CHECK(o.observations_finite);
  CHECK(rig.env.stats().steps == 600);
  const AdapterStats& a = rig.env.adapter().stats();
  CHECK(a.foreign_packets > 0);  // the forged states, counted and dropped
  const nlohmann::json b = rig.process.stop();
  INFO("flooder datagrams " << sent << "; bridge " << b.dump() << "; adapter foreign " << a.foreign_packets);
  check_bridge_saw_only_safe_commands(b);
  CHECK(b["foreign_in"].get<long>() > 0);  // the forged resets
  CHECK(b["bad_in"].get<long>() > 0);      // the empty datagrams
  // Only the agent's own resets (the first one and the three episodes', with a few re-sent
  // ones at most) reached the robot, none of the forged ones (about one every 10 ms).
  CHECK(b["resets"].get<long>() <= 4 + rig.env.stats().resends);
}

namespace {
/// A key file of 64 hex digits in a fresh temporary directory.
std::string write_key_file(const std::string& name, char digit) {
  const auto dir = std::filesystem::temp_directory_path() / ("hympo_key_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << std::string(64, digit) << "\n";
  return path.string();
}
}  // namespace

TEST_CASE("protocol: with a key every packet is authenticated, and a forged or re-keyed one is rejected",
          "[hardware][protocol][security]") {
  if (!kHaveMac) {
    WARN("built without libsodium: packet authentication is not tested");
    return;
  }
  const Key key = load_key(write_key_file("a.key", '7')), other = load_key(write_key_file("b.key", '8'));
  Packet p;
  p.type = Type::command;
  p.count = 1;
  p.seq = 5;
  p.session = 0x1234567890abcdefull;
  p.values[0] = 1.5;
  std::uint8_t buf[kMaxPacket];
  const std::size_t n = encode(p, buf, &key);
  REQUIRE(n == kHeader + 8 + 4 + kMacBytes);
  Packet q;
  REQUIRE(parse(buf, n, q, &key) == ParseError::ok);
  CHECK(q.session == p.session);
  CHECK(q.values[0] == 1.5);
  CHECK(parse(buf, n, q, &other) == ParseError::bad_mac);               // another key
  CHECK(parse(buf, n, q) == ParseError::bad_length);                    // a keyed packet on an unkeyed link
  CHECK(parse(buf, n - kMacBytes, q, &key) == ParseError::bad_length);  // the tag stripped
  // A forger who knows the format but not the key: a changed command with a valid CRC.
  p.values[0] = 2.0;
  std::uint8_t forged[kMaxPacket];
  const std::size_t m = encode(p, forged);
  std::memcpy(forged + m, buf + n - kMacBytes, kMacBytes);  // the old tag
  CHECK(parse(forged, m + kMacBytes, q, &key) == ParseError::bad_mac);
  int accepted = 0;
  for (std::size_t i = 0; i < n; ++i) {  // every single-bit change of the packet or its tag
    buf[i] ^= 0x10;
    accepted += parse(buf, n, q, &key) == ParseError::ok;
    buf[i] ^= 0x10;
  }
  CHECK(accepted == 0);
  CHECK_THROWS_WITH(load_key(write_key_file("short.key", 'z')), Catch::Contains("not 64 hex digits"));
  // An endless device is not read to the end (it ran out of memory before).
  CHECK_THROWS_WITH(load_key("/dev/zero"), Catch::Contains("longer than 256 bytes, so not a key"));
}

TEST_CASE("adapter: a state that does not echo the session nonce is dropped", "[hardware][security]") {
  UdpSocket robot(0);
  UdpAdapter adapter(robot.port(), 3, 1);
  std::thread fake([&] {  // the robot's side: answer the first reset twice, wrong nonce first
    std::uint8_t buf[kMaxPacket + 16];
    sockaddr_in from{};
    Packet reset;
    for (;;) {
      const long n = robot.receive(buf, sizeof buf, std::chrono::milliseconds(2000), &from);
      if (n < 0) return;
      if (parse(buf, static_cast<std::size_t>(n), reset) == ParseError::ok && reset.type == Type::reset) break;
    }
    Packet st;
    st.type = Type::state;
    st.count = 3;
    st.ack = reset.seq;
    st.aux = 7;
    st.session = reset.session + 1;  // a stranger who guessed wrong
    st.values[0] = 9.0;
    robot.send_to(buf, encode(st, buf), from);
    st.aux = 8;
    st.session = reset.session;
    st.values[0] = 0.25;
    robot.send_to(buf, encode(st, buf), from);
  });
  hympo::hw::Sensors s;
  const auto status = adapter.reset(3, s, std::chrono::milliseconds(1500));
  fake.join();
  REQUIRE(status == hympo::hw::ReadStatus::ok);
  CHECK(s.values(0) == 0.25);  // the state of this session, not the stranger's
  CHECK(s.sequence == 8u);
  CHECK(adapter.stats().wrong_session == 1);
  CHECK(adapter.session() != 0);
  CHECK(UdpAdapter(robot.port(), 3, 1).session() != adapter.session());  // a nonce per adapter
}

TEST_CASE("bridge with a key: episodes complete, and well-formed packets without the key are dropped",
          "[hardware][bridge][security]") {
  if (!kHaveMac) {
    WARN("built without libsodium: packet authentication is not tested");
    return;
  }
  const std::string key_file = write_key_file("bridge.key", 'c');
  Rig rig({"--key-file", key_file}, Rig::config(), load_key(key_file));
  std::atomic<bool> stop{false};
  std::thread forger([&] {  // a sender without the key: well-formed resets and commands (CRC ok)
    UdpSocket s(0);
    const sockaddr_in robot = UdpSocket::address("127.0.0.1", static_cast<std::uint16_t>(rig.process.port()));
    std::uint8_t buf[kMaxPacket];
    for (std::uint32_t i = 0; !stop; ++i) {
      Packet p;
      p.type = i % 2 ? Type::command : Type::reset;
      p.count = i % 2 ? 1 : 0;
      p.values[0] = 1.9;
      p.seq = 1000000 + i;
      p.session = rig.env.adapter().session();  // even knowing the nonce
      s.send_to(buf, encode(p, buf), robot);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  const Outcome o = run(rig.env, 2);
  stop = true;
  forger.join();
  CHECK(o.completed == 2);
  CHECK(o.aborted == 0);
  const nlohmann::json b = rig.process.stop();
  INFO("bridge " << b.dump());
  check_bridge_saw_only_safe_commands(b);
  CHECK(b["bad_in"].get<long>() > 100);  // every forged packet: no tag
  CHECK(b["resets"].get<long>() <= 2 + rig.env.stats().resends);
}

namespace {
/// The agent's side written by hand, with the key, keeping every packet it sends (as a
/// recorder on the path would see them).
struct HandClient {
  UdpSocket sock{0};
  sockaddr_in robot;
  const Key* key;
  std::uint64_t session;
  std::uint64_t challenge = 0;
  std::uint32_t seq = 0;
  std::vector<std::vector<std::uint8_t>> sent;
  HandClient(int port, const Key& k, std::uint64_t nonce)
      : robot(UdpSocket::address("127.0.0.1", static_cast<std::uint16_t>(port))), key(&k), session(nonce) {}
  void send(Packet p) {
    p.session = session;
    p.challenge = challenge;
    p.seq = ++seq;
    std::uint8_t buf[kMaxPacket];
    const std::size_t n = encode(p, buf, key);
    sent.emplace_back(buf, buf + n);
    sock.send_to(buf, n, robot);
  }
  /// The next authentic packet of `type` for this session within `ms` milliseconds.
  std::optional<Packet> receive(Type type, int ms) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
    std::uint8_t buf[kMaxPacket + 16];
    while (std::chrono::steady_clock::now() < until) {
      const long n = sock.receive(buf, sizeof buf, std::chrono::milliseconds(10));
      Packet p;
      if (n > 0 && parse(buf, static_cast<std::size_t>(n), p, key) == ParseError::ok && p.type == type &&
          p.session == session)
        return p;
    }
    return std::nullopt;
  }
  /// Opens a session: a reset, the robot's challenge, the reset with it, a state that follows it.
  bool open(int ms) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
    while (std::chrono::steady_clock::now() < until) {
      Packet r;
      r.type = Type::reset;
      r.aux = 5;
      send(r);
      if (const auto c = receive(Type::challenge, 100)) {
        challenge = c->challenge;
        send(r);
        for (auto st = receive(Type::state, 200); st; st = receive(Type::state, 200))
          if (st->ack == seq && st->challenge == challenge) return true;
      }
    }
    return false;
  }
  void command(double u) {
    Packet c;
    c.type = Type::command;
    c.count = 1;
    c.values[0] = u;
    send(c);
  }
};

/// A keyed bridge at the tests' speed whose sessions time out after 0.3 s of quiet.
std::vector<std::string> keyed_bridge(const std::string& key_file) {
  return {"--speed", std::to_string(kSpeed), "--key-file", key_file, "--session-timeout", "0.3", "--idle-exit", "20"};
}
}  // namespace

TEST_CASE("protocol: a robot's challenges differ per sender and nonce, and every opened session voids them",
          "[hardware][protocol][security]") {
  Challenges a, b;
  const std::uint64_t c = a.of(0x0100007f, 5000, 42);
  CHECK(c != 0);
  CHECK(a.of(0x0100007f, 5000, 42) == c);  // answerable: the same sender gets the same one back
  CHECK(a.of(0x0100007f, 5001, 42) != c);  // another port
  CHECK(a.of(0x0100007f, 5000, 43) != c);  // another nonce
  CHECK(b.of(0x0100007f, 5000, 42) != c);  // another robot process (its own secret)
  a.opened();
  CHECK(a.of(0x0100007f, 5000, 42) != c);  // once a session opened, no old challenge opens another
}

TEST_CASE("bridge with a key: a recorded session replayed later, from another port, runs nothing",
          "[hardware][bridge][security]") {
  // Version 2 of the protocol took a replayed session for a new one: its reset and 400
  // commands ran again on a fresh bridge with the same key, or on the same bridge once the
  // client had been quiet for the session timeout. Now every session carries the robot's
  // challenge, which the replay cannot renew without the key.
  if (!kHaveMac) {
    WARN("built without libsodium: packet authentication is not tested");
    return;
  }
  const std::string key_file = write_key_file("replay.key", 'd');
  const Key key = load_key(key_file);
  const std::vector<std::string> args = keyed_bridge(key_file);
  BridgeProcess first(HYMPO_BRIDGE_EXE, args);
  HandClient client(first.port(), key, 0x0123456789abcdefull);
  REQUIRE(client.open(3000));
  for (int i = 0; i < 20; ++i) {
    client.command(0.5);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const auto recording = client.sent;
  auto replay = [&](int port) {
    UdpSocket s(0);  // another port, as a replaying host would have
    const sockaddr_in robot = UdpSocket::address("127.0.0.1", static_cast<std::uint16_t>(port));
    for (int round = 0; round < 2; ++round)
      for (const auto& b : recording) {
        s.send_to(b.data(), b.size(), robot);
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
  };
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // the client is quiet: 2 x the timeout
  replay(first.port());
  const nlohmann::json a = first.stop();
  INFO("the same bridge: " << a.dump());
  CHECK(a["resets"].get<long>() == 1);      // the client's own, once
  CHECK(a["commands"].get<long>() == 20);   // its own 20, none replayed
  CHECK(a["challenges"].get<long>() >= 2);  // the client's first reset, and the replayed ones
  BridgeProcess fresh(HYMPO_BRIDGE_EXE, args);
  replay(fresh.port());
  const nlohmann::json b = fresh.stop();
  INFO("a fresh bridge with the same key: " << b.dump());
  CHECK(b["resets"].get<long>() == 0);
  CHECK(b["commands"].get<long>() == 0);
  CHECK(b["challenges"].get<long>() >= 1);
  CHECK(b["foreign_in"].get<long>() >= 20);  // the commands of a session it never opened
}

TEST_CASE("bridge with a key: old packets sent again do not keep a quiet session alive",
          "[hardware][bridge][security]") {
  // The last-seen time was refreshed before the sequence check, so re-sending two old
  // authentic packets (from the client's own address, as a host on the path can) kept the
  // session active for ever and locked the rightful client out of a new one.
  if (!kHaveMac) {
    WARN("built without libsodium: packet authentication is not tested");
    return;
  }
  const std::string key_file = write_key_file("alive.key", 'e');
  const Key key = load_key(key_file);
  BridgeProcess robot(HYMPO_BRIDGE_EXE, keyed_bridge(key_file));
  HandClient old(robot.port(), key, 0x1111);
  REQUIRE(old.open(3000));
  for (int i = 0; i < 3; ++i) old.command(0.1);
  const auto last_two = std::vector<std::vector<std::uint8_t>>(old.sent.end() - 2, old.sent.end());
  std::atomic<bool> stop{false};
  std::thread resender([&] {  // every 20 ms, the session's last two packets again
    while (!stop) {
      for (const auto& b : last_two) old.sock.send_to(b.data(), b.size(), old.robot);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  const JoinOnExit join_on_exit{stop, resender};
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  HandClient fresh(robot.port(), key, 0x2222);
  const bool opened = fresh.open(2000);
  stop = true;
  resender.join();
  const nlohmann::json b = robot.stop();
  INFO("bridge " << b.dump());
  CHECK(opened);
  CHECK(b["resets"].get<long>() == 2);
}
