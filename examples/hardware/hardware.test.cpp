// SPDX-License-Identifier: Apache-2.0
// The UDP robot bridge end to end: the protocol rejects every damaged packet, and for each
// fault the bridge can inject, an episode through RobotEnv<UdpAdapter, PendulumTask> either
// completes (the fault was recovered) or ends in a safe stop with a report naming the fault;
// the bridge never receives an unsafe command and nothing corrupt reaches an agent's replay.
// Each test starts its own bridge process (HYMPO_BRIDGE_EXE) at 10x real time.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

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
  Rig(std::vector<std::string> faults, hympo::hw::RobotEnvConfig cfg = config())
      : process(HYMPO_BRIDGE_EXE, with_speed(std::move(faults))),
        env(UdpAdapter(static_cast<std::uint16_t>(process.port()), 3, 1), task(), cfg) {}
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
  buf[4] = 2;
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
        Packet p;
        p.type = Type::reset;
        p.seq = 1000000 + i;
        p.aux = 99;
        s.send_to(buf, encode(p, buf), robot);
        Packet st;
        st.type = Type::state;
        st.count = 3;
        st.seq = i;
        st.ack = 0xfffffff0u;
        st.aux = 1ull << 40;
        st.values = {0.5, 0.5, 0.0};
        s.send_to(buf, encode(st, buf), agent);
      }
      sent += 1;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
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
  // Only the agent's own resets reached the robot (a few re-sent ones at most), none of the
  // forged ones (about one every 10 ms).
  CHECK(b["resets"].get<long>() <= 3 + rig.env.stats().resends);
}
