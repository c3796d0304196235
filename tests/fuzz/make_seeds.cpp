// SPDX-License-Identifier: Apache-2.0
// Writes the fuzzers' seed corpora: a real checkpoint and policy file of a small agent (as
// whole files and as payloads, see fuzz_common.hpp) and one packet of each protocol type.
#include <filesystem>
#include <fstream>
#include <string>

#include "../../examples/hardware/protocol.hpp"
#include "../support/toy_envs.hpp"

namespace fs = std::filesystem;

static void write(const fs::path& p, const std::string& bytes) {
  std::ofstream f(p, std::ios::binary);
  f << bytes;
}

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const fs::path root = argv[1];
  for (const char* d : {"checkpoint", "policy", "udp_packet"}) fs::create_directories(root / d);
  toy::PointMass env;
  hympo::AgentConfig c = hympo::AgentConfig::small();
  c.policy.hidden = {8};
  c.critic.hidden = {8};
  c.batch_size = 4;
  c.warmup_steps = 50;
  c.replay.capacity = 300;
  hympo::Agent<toy::PointMass> agent(env.spec(), c, 1, toy::quiet());
  agent.train(env, 120);
  const fs::path ck = root / "checkpoint.hympo", pol = root / "policy.hympo";
  agent.save(ck.string());
  agent.export_policy(pol.string());
  for (auto [file, dir] : {std::pair{ck, "checkpoint"}, std::pair{pol, "policy"}}) {
    const std::string bytes = hympo::io::read_file(file.string());
    write(root / dir / "file", std::string(1, '\0') + bytes);
    write(root / dir / "payload", std::string(1, '\1') + bytes.substr(hympo::io::kHeaderBytes));
  }
  for (int t = 1; t <= 4; ++t) {
    bridge::Packet p;
    p.type = static_cast<bridge::Type>(t);
    p.count = t == 2 ? 1 : (t == 4 ? 3 : 0);
    p.seq = 10u + static_cast<unsigned>(t);
    p.ack = 9;
    p.aux = 42;
    for (int i = 0; i < p.count; ++i) p.values[static_cast<std::size_t>(i)] = 0.5 * i;
    std::uint8_t buf[bridge::kMaxPacket];
    const std::size_t n = bridge::encode(p, buf);
    write(root / "udp_packet" / ("type" + std::to_string(t)), std::string(reinterpret_cast<char*>(buf), n));
  }
  return 0;
}
