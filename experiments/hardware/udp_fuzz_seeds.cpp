// SPDX-License-Identifier: Apache-2.0
// Writes the seed corpus of the UDP packet fuzzer (udp_packet.fuzz.cpp): one valid packet of
// each protocol type, into the directory given as the only argument.
#include <filesystem>
#include <fstream>
#include <string>

#include "protocol.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  for (int t = 1; t <= 5; ++t) {
    bridge::Packet p;
    p.type = static_cast<bridge::Type>(t);
    p.count = t == 2 ? 1 : (t == 4 ? 3 : 0);
    p.seq = 10u + static_cast<unsigned>(t);
    p.ack = 9;
    p.aux = 42;
    p.challenge = t == 1 ? 0 : 0x5eed5eed5eedull;
    for (int i = 0; i < p.count; ++i) p.values[static_cast<std::size_t>(i)] = 0.5 * i;
    std::uint8_t buf[bridge::kMaxPacket];
    const std::size_t n = bridge::encode(p, buf);
    std::ofstream f(dir / ("type" + std::to_string(t)), std::ios::binary);
    f.write(reinterpret_cast<const char*>(buf), static_cast<std::streamsize>(n));
    if (!f) return 1;
  }
  return 0;
}
