// SPDX-License-Identifier: Apache-2.0
// The robot bridge's UDP protocol, version 3: one datagram per packet, little-endian on the
// wire whatever the host, every packet checksummed (CRC-32, IEEE 802.3 polynomial) and, with
// a key, authenticated (libsodium's crypto_auth, HMAC-SHA-512-256, 32-byte tag).
//
//   offset  size  field
//        0     4  magic "HYRB"
//        4     1  version (2)
//        5     1  type: 1 reset, 2 command, 3 stop (agent -> robot); 4 state, 5 challenge
//                 (robot -> agent)
//        6     2  count: number of values (<= 64)
//        8     4  seq: the sender's packet number (increasing)
//       12     4  ack: in a state, the seq of the newest reset or command it follows; in a
//                 challenge, the seq of the reset it answers
//       16     8  time: robot time in seconds (state), 0 otherwise
//       24     8  aux: reset: the episode's seed; state: the robot's tick counter (sensor sequence)
//       32     8  session: the agent's random session nonce, echoed in every state
//       40     8  challenge: the robot's nonce for this session (0 in a first reset)
//       48  8 x n values (f64): command or sensor values
//   48+8n      4  CRC-32 of bytes [0, 48 + 8n)
//   52+8n     32  with a key only: crypto_auth tag of bytes [0, 52 + 8n)
//
// A session opens in two round trips: the agent's reset without the robot's challenge is
// answered by a challenge packet (nothing else happens), and the reset again with that
// challenge opens the session. Every later packet of the session, both ways, carries it. The
// robot draws a new challenge for each session it opens, so a recorded session replayed later
// (to the same robot, or to a fresh one with the same key) carries a challenge the robot no
// longer accepts (version 2 had only the agent's nonce, and a replay was taken as new).
//
// parse() accepts exactly one well-formed packet (authentic, when given the key) and says what
// is wrong with anything else; it never reads outside the buffer (fuzzed by
// udp_packet.fuzz.cpp). The key is 32 bytes, in a file as 64 hex digits or raw (load_key).
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <stdexcept>
#include <string>

#ifdef HYMPO_WITH_SODIUM
#include <sodium.h>
#endif

namespace bridge {

inline constexpr std::uint32_t kMagic = 0x42525948u;  // "HYRB" read as little-endian u32
inline constexpr std::uint8_t kVersion = 3;
inline constexpr std::size_t kHeader = 48;
inline constexpr std::size_t kMaxValues = 64;
inline constexpr std::size_t kMacBytes = 32;
inline constexpr std::size_t kMaxPacket = kHeader + 8 * kMaxValues + 4 + kMacBytes;

/// This build can authenticate packets (libsodium found at configure time).
inline constexpr bool kHaveMac =
#ifdef HYMPO_WITH_SODIUM
    true;
#else
    false;
#endif

/// The shared secret of an authenticated link.
struct Key {
  std::array<std::uint8_t, 32> bytes{};
};

/// Reads a key file: 64 hex digits (an optional trailing newline) or 32 raw bytes. Throws
/// std::runtime_error naming the file and what is wrong; in a build without libsodium, always.
inline Key load_key(const std::string& path) {
  if (!kHaveMac)
    throw std::runtime_error("--key-file " + path +
                             ": this build has no libsodium (Debian: libsodium-dev); "
                             "packets cannot be authenticated");
#ifdef HYMPO_WITH_SODIUM
  if (sodium_init() < 0) throw std::runtime_error("libsodium could not be initialised");
#endif
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("--key-file " + path + ": cannot be read");
  // A key is 32 raw bytes or 64 hex digits: read a little more than that, never the whole of
  // whatever the path names (/dev/zero would be read until memory runs out).
  std::string b(257, '\0');
  f.read(b.data(), static_cast<std::streamsize>(b.size()));
  b.resize(static_cast<std::size_t>(f.gcount()));
  if (b.size() > 256)
    throw std::runtime_error("--key-file " + path +
                             ": longer than 256 bytes, so not a key (32 raw bytes or 64 hex digits)");
  Key k;
  if (b.size() == 32) {
    std::memcpy(k.bytes.data(), b.data(), 32);
    return k;
  }
  while (!b.empty() && (b.back() == '\n' || b.back() == '\r')) b.pop_back();
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  if (b.size() != 64)
    throw std::runtime_error("--key-file " + path + ": " + std::to_string(b.size()) +
                             " bytes; a key is 64 hex digits or 32 raw bytes");
  for (std::size_t i = 0; i < 32; ++i) {
    const int hi = hex(b[2 * i]), lo = hex(b[2 * i + 1]);
    if (hi < 0 || lo < 0) throw std::runtime_error("--key-file " + path + ": not 64 hex digits");
    k.bytes[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  return k;
}

/// The robot's session challenges: a keyed hash of a secret drawn at start-up, the number of
/// sessions opened so far, and the sender's address, port and session nonce. Nothing is held
/// between a challenge and the reset that answers it (a flood of first resets fills no table),
/// and no challenge repeats across sessions or robot processes. With libsodium the hash is
/// BLAKE2b (crypto_generichash); without it the link is not authenticated anyway, and a
/// splitmix64 mix of a random_device secret stands in.
class Challenges {
 public:
  Challenges() {
#ifdef HYMPO_WITH_SODIUM
    if (sodium_init() < 0) throw std::runtime_error("libsodium could not be initialised");
    randombytes_buf(secret_.data(), secret_.size());
#else
    std::random_device rd;
    for (auto& b : secret_) b = static_cast<std::uint8_t>(rd());
#endif
  }
  /// The challenge for a session nonce from an address and port (never 0).
  std::uint64_t of(std::uint32_t address, std::uint16_t port, std::uint64_t session) const {
    std::array<std::uint8_t, 22> in{};
    for (int i = 0; i < 8; ++i) in[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(opened_ >> (8 * i));
    for (int i = 0; i < 4; ++i) in[static_cast<std::size_t>(8 + i)] = static_cast<std::uint8_t>(address >> (8 * i));
    for (int i = 0; i < 2; ++i) in[static_cast<std::size_t>(12 + i)] = static_cast<std::uint8_t>(port >> (8 * i));
    for (int i = 0; i < 8; ++i) in[static_cast<std::size_t>(14 + i)] = static_cast<std::uint8_t>(session >> (8 * i));
    std::uint64_t h = 0;
#ifdef HYMPO_WITH_SODIUM
    std::array<std::uint8_t, 16> out{};
    crypto_generichash(out.data(), out.size(), in.data(), in.size(), secret_.data(), secret_.size());
    for (int i = 0; i < 8; ++i) h |= static_cast<std::uint64_t>(out[static_cast<std::size_t>(i)]) << (8 * i);
#else
    auto mix = [](std::uint64_t z) {
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
      return z ^ (z >> 31);
    };
    for (std::size_t i = 0; i < secret_.size(); ++i)
      h = mix(h ^ (static_cast<std::uint64_t>(secret_[i]) << (8 * (i % 8))));
    for (std::uint8_t b : in) h = mix(h ^ b);
#endif
    return h == 0 ? 1 : h;
  }
  /// A session was opened: every challenge given out so far is void.
  void opened() { ++opened_; }

 private:
  std::array<std::uint8_t, 32> secret_{};
  std::uint64_t opened_ = 0;
};

enum class Type : std::uint8_t { reset = 1, command = 2, stop = 3, state = 4, challenge = 5 };

struct Packet {
  Type type = Type::state;
  std::uint16_t count = 0;
  std::uint32_t seq = 0, ack = 0;
  double time = 0;
  std::uint64_t aux = 0;
  std::uint64_t session = 0;
  std::uint64_t challenge = 0;
  std::array<double, kMaxValues> values{};
};

enum class ParseError { ok, too_short, bad_magic, bad_version, bad_type, bad_count, bad_length, bad_checksum, bad_mac };

inline const char* to_string(ParseError e) {
  switch (e) {
    case ParseError::ok:
      return "ok";
    case ParseError::too_short:
      return "shorter than a header";
    case ParseError::bad_magic:
      return "bad magic";
    case ParseError::bad_version:
      return "unsupported protocol version";
    case ParseError::bad_type:
      return "unknown packet type";
    case ParseError::bad_count:
      return "too many values";
    case ParseError::bad_length:
      return "length does not match the value count";
    case ParseError::bad_checksum:
      return "checksum mismatch";
    case ParseError::bad_mac:
      return "authentication failed (wrong key or forged)";
  }
  return "?";
}

namespace detail {
constexpr std::array<std::uint32_t, 256> crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
inline constexpr auto kCrcTable = crc_table();

inline void put_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void put_u64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline std::uint16_t get_u16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
inline std::uint32_t get_u32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return v;
}
inline std::uint64_t get_u64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}
inline void put_f64(std::uint8_t* p, double v) { put_u64(p, std::bit_cast<std::uint64_t>(v)); }
inline double get_f64(const std::uint8_t* p) { return std::bit_cast<double>(get_u64(p)); }
}  // namespace detail

inline std::uint32_t crc32(const std::uint8_t* p, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) c = detail::kCrcTable[(c ^ p[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

/// Encodes `p` into `out` (at least kMaxPacket bytes), with the tag of `key` when given;
/// returns the packet's size, 0 when p.count > kMaxValues (or a key without libsodium).
inline std::size_t encode(const Packet& p, std::uint8_t* out, const Key* key = nullptr) {
  if (p.count > kMaxValues || (key && !kHaveMac)) return 0;
  using namespace detail;
  put_u32(out, kMagic);
  out[4] = kVersion;
  out[5] = static_cast<std::uint8_t>(p.type);
  put_u16(out + 6, p.count);
  put_u32(out + 8, p.seq);
  put_u32(out + 12, p.ack);
  put_f64(out + 16, p.time);
  put_u64(out + 24, p.aux);
  put_u64(out + 32, p.session);
  put_u64(out + 40, p.challenge);
  for (std::size_t i = 0; i < p.count; ++i) put_f64(out + kHeader + 8 * i, p.values[i]);
  const std::size_t body = kHeader + 8 * static_cast<std::size_t>(p.count);
  put_u32(out + body, crc32(out, body));
  if (!key) return body + 4;
#ifdef HYMPO_WITH_SODIUM
  crypto_auth(out + body + 4, out, body + 4, key->bytes.data());
#endif
  return body + 4 + kMacBytes;
}

/// Decodes one datagram of `n` bytes into `out` (untouched unless ok). With `key`, the packet
/// must carry that key's tag; without, it must carry none.
inline ParseError parse(const std::uint8_t* data, std::size_t n, Packet& out, const Key* key = nullptr) {
  using namespace detail;
  if (data == nullptr || n < kHeader + 4) return ParseError::too_short;
  if (get_u32(data) != kMagic) return ParseError::bad_magic;
  if (data[4] != kVersion) return ParseError::bad_version;
  const std::uint8_t type = data[5];
  if (type < 1 || type > 5) return ParseError::bad_type;
  const std::uint16_t count = get_u16(data + 6);
  if (count > kMaxValues) return ParseError::bad_count;
  const std::size_t body = kHeader + 8 * static_cast<std::size_t>(count);
  if (n != body + 4 + (key ? kMacBytes : 0)) return ParseError::bad_length;
  if (crc32(data, body) != get_u32(data + body)) return ParseError::bad_checksum;
  if (key) {
#ifdef HYMPO_WITH_SODIUM
    if (crypto_auth_verify(data + body + 4, data, body + 4, key->bytes.data()) != 0) return ParseError::bad_mac;
#else
    return ParseError::bad_mac;
#endif
  }
  Packet p;
  p.type = static_cast<Type>(type);
  p.count = count;
  p.seq = get_u32(data + 8);
  p.ack = get_u32(data + 12);
  p.time = get_f64(data + 16);
  p.aux = get_u64(data + 24);
  p.session = get_u64(data + 32);
  p.challenge = get_u64(data + 40);
  for (std::size_t i = 0; i < count; ++i) p.values[i] = get_f64(data + kHeader + 8 * i);
  out = p;
  return ParseError::ok;
}

}  // namespace bridge
