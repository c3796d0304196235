// SPDX-License-Identifier: Apache-2.0
// What the two UDP demos share: the bridge options (connect to a running bridge with --port,
// or start one with --speed and fault flags), the RobotEnv over a UdpAdapter, and a
// simulator evaluation of a policy (to compare with the same policy through the bridge).
#pragma once

#include <CLI/CLI.hpp>
#include <hympo/hympo.hpp>
#include <nlohmann/json.hpp>

#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <tasks/classic/pendulum.hpp>
#include "pendulum_robot.hpp"
#include "spawn.hpp"
#include "udp_adapter.hpp"

namespace bridge {

using PendulumRobotEnv = hympo::hw::RobotEnv<UdpAdapter, PendulumTask>;

struct RobotOptions {
  int port = 0;             ///< a running bridge; 0: start one
  std::string bridge_exe;   ///< default: next to this program
  double speed = 10.0;      ///< real-time factor of a bridge started here
  std::string bridge_args;  ///< extra flags for a bridge started here (fault injection)
  std::string key_file;     ///< authenticate every packet (a bridge started here gets it too)
};

inline void add_robot_options(CLI::App& app, RobotOptions& r) {
  app.add_option("--port", r.port, "UDP port of a running hympo_robot_bridge (0: start one)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  app.add_option("--bridge", r.bridge_exe, "the bridge program to start (default: next to this one)");
  app.add_option("--speed", r.speed, "real-time factor of the bridge (1: the pendulum's 20 Hz)")
      ->check(CLI::Range(0.01, 1000.0))
      ->capture_default_str();
  app.add_option("--bridge-args", r.bridge_args, "extra flags for the bridge, e.g. \"--drop 0.05 --nan-prob 0.001\"");
  app.add_option("--key-file", r.key_file,
                 "authenticate every packet with this 32-byte key (64 hex digits; the bridge needs the same)")
      ->check(CLI::ExistingFile);
}

/// A started bridge (if any) and the environment that talks to it.
struct Robot {
  std::unique_ptr<BridgeProcess> process;
  std::unique_ptr<PendulumRobotEnv> env;
  nlohmann::json stop() {
    if (env) env->safe_stop();
    return process ? process->stop() : nlohmann::json();
  }
};

inline Robot connect(const RobotOptions& o, const char* argv0) {
  Robot r;
  int port = o.port;
  if (port == 0) {
    std::vector<std::string> args{"--speed", std::to_string(o.speed), "--idle-exit", "30"};
    if (!o.key_file.empty()) args.insert(args.end(), {"--key-file", o.key_file});
    std::istringstream extra(o.bridge_args);
    for (std::string a; extra >> a;) args.push_back(a);
    r.process =
        std::make_unique<BridgeProcess>(o.bridge_exe.empty() ? BridgeProcess::default_exe(argv0) : o.bridge_exe, args);
    port = r.process->port();
  }
  PendulumTask task;
  task.speed = o.speed;
  hympo::hw::RobotEnvConfig cfg;
  cfg.pace = false;  // the robot's own loop paces: each state arrives at its tick
  cfg.read_retries = 3;
  std::optional<Key> key;
  if (!o.key_file.empty()) key = load_key(o.key_file);
  r.env = std::make_unique<PendulumRobotEnv>(UdpAdapter(static_cast<std::uint16_t>(port), PendulumModel::sensor_dims,
                                                        PendulumModel::command_dims, "127.0.0.1", key),
                                             task, cfg);
  return r;
}

/// Mean return of `runner`'s mode in the simulator (gym's reward), over `episodes` episodes.
template <class Runner>
double simulator_return(Runner& runner, int episodes, std::uint64_t seed) {
  pendulum::PendulumContinuous sim;
  hympo::Rng rng(seed, 0x51);
  double total = 0;
  for (int e = 0; e < episodes; ++e) {
    hympo::TimeStep ts = sim.reset(rng);
    while (!ts.last()) {
      ts = sim.step(runner.act(ts.observation));
      total += ts.reward;
    }
  }
  return total / episodes;
}

inline nlohmann::json env_report(const PendulumRobotEnv& env) {
  const hympo::hw::RobotEnvStats s = env.stats();
  const AdapterStats& a = env.adapter().stats();
  nlohmann::json faults = nlohmann::json::array();
  for (const auto& f : env.faults()) {
    if (faults.size() >= 5) break;
    faults.push_back(f.message);
  }
  return {{"steps", s.steps},
          {"episodes", s.episodes},
          {"aborted_episodes", s.aborted_episodes},
          {"read_timeouts", s.read_timeouts},
          {"resends", s.resends},
          {"watchdog_fires", s.watchdog_fires},
          {"bad_packets", a.bad_packets},
          {"foreign_packets", a.foreign_packets},
          {"wrong_session", a.wrong_session},
          {"old_states", a.old_states},
          {"repeated_states", a.repeated_states},
          {"first_faults", faults}};
}

}  // namespace bridge
