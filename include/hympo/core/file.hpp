/// @file file.hpp
/// hympo's file container around a serialised payload (serialize.hpp), and an atomic file
/// write (temporary file, fsync, rename, fsync of the directory), so that a failed or
/// interrupted save leaves the previous file intact.
///
/// Container layout (little-endian host order; the header records the byte order):
///   0  char[8]  magic "HYMPO\x01\x02\x03"
///   8  u32      format version of the kind (format_version(kind))
///  12  u32      kind (Kind: checkpoint, policy)
///  16  u32      0x01020304 (byte-order mark)
///  20  u32      reserved (0)
///  24  u64      payload size in bytes
///  32  u64      FNV-1a 64 of the payload
///  40  ...      payload
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "hympo/core/error.hpp"
#include "hympo/core/linkage.hpp"
#include "hympo/core/serialize.hpp"
#include "hympo/core/types.hpp"

namespace hympo::io {

inline constexpr char kMagic[8] = {'H', 'Y', 'M', 'P', 'O', '\x01', '\x02', '\x03'};
inline constexpr std::uint32_t kByteOrderMark = 0x01020304u;
inline constexpr std::size_t kHeaderBytes = 40;

/// checkpoint and policy are files; chunk and params are the messages of distributed training
/// (dist/message.hpp), sealed the same way so that a corrupt or foreign message is refused.
enum class Kind : std::uint32_t { checkpoint = 1, policy = 2, chunk = 3, params = 4 };
HYMPO_DEF const char* kind_name(std::uint32_t k);
/// Each kind has its own format version. Checkpoints: 1 = hympo 0.1 up to 12963dc; 2 = the run
/// state (episode count, the last returns, the update budget) and the learned configuration
/// only (the run options are not stored); 3 = padded replay sequences (every stored transition
/// starts one), the action penalty's temperature among the duals and the observation
/// normalizer. Policy files: 1; 2 = an optional observation normalizer after the parameters
/// (version-1 policy files still load: they have none). Checkpoints 4 = the replay's action
/// masks (a flag, then the masks of the used slots; version 3 still loads: it has none); 5 =
/// AgentConfig::uniform_exploration (versions 3 and 4 load with it 0); 6 = its schedule,
/// uniform_exploration_initial and _steps (older versions load with no schedule). Chunk
/// messages 2 = the observations' action masks; params messages: 1.
inline constexpr std::uint32_t format_version(Kind k) {
  return k == Kind::checkpoint ? 6u : k == Kind::policy ? 2u : k == Kind::chunk ? 2u : 1u;
}
/// The oldest version of the kind that this hympo still reads.
inline constexpr std::uint32_t oldest_readable_version(Kind k) {
  return k == Kind::checkpoint ? 3u : k == Kind::chunk ? 2u : 1u;
}

/// Header + payload, in the kind's current format version (or `version`, to write an older
/// one whose payload the caller built, e.g. in compatibility tests).
HYMPO_DEF std::string seal(Kind kind, const std::string& payload, std::uint32_t version = 0);

/// A lower bound on the parameters of an MLP in -> hidden... -> out (its weights alone).
HYMPO_DEF double mlp_weight_count(double in, const std::vector<Index>& hidden, double out);

/// The weights of an agent's two networks for `obs` observation dims, `continuous` action dims
/// and `logits` categorical choices: the policy (obs -> policy_hidden -> 2 continuous + logits)
/// and the critic (obs + continuous + logits -> critic_hidden -> 1). The one formula behind the
/// memory estimate and the size checks of checkpoints and policy files.
struct NetworkWeights {
  double policy = 0, critic = 0;
};
inline NetworkWeights network_weights(double obs, double continuous, double logits,
                                      const std::vector<Index>& policy_hidden,
                                      const std::vector<Index>& critic_hidden = {}) {
  return {mlp_weight_count(obs, policy_hidden, 2 * continuous + logits),
          mlp_weight_count(obs + continuous + logits, critic_hidden, 1.0)};
}

/// The payload of a sealed file, after checking magic, version, kind, size and checksum;
/// `version` (optional) receives the file's format version.
HYMPO_DEF std::string_view unseal(std::string_view file, Kind kind, const std::string& path,
                                  std::uint32_t* version_out = nullptr);

/// Removes the temporary files `<dir>/<prefix><pid>` of earlier saves whose process no longer
/// exists (a save killed mid-way leaves its temporary file behind; the target is intact).
HYMPO_DEF void remove_stale_temporaries(const std::filesystem::path& dir, const std::string& prefix);

/// Writes `bytes` to `path` atomically: a temporary file in the same directory, fsync, rename
/// over `path`, fsync of the directory. On any failure the temporary file is removed, `path`
/// is untouched and IoError names the step that failed.
HYMPO_DEF void atomic_write(const std::string& path, const std::string& bytes);

/// The file's bytes; IoError when it cannot be read. A directory is refused by name, and a
/// hympo file is read up to the size its header states (plus one byte, so that unseal() sees
/// a file that was appended to): a path such as /dev/zero cannot make it read for ever.
HYMPO_DEF std::string read_file(const std::string& path);

#if HYMPO_HEADER_DEFINITIONS
// Definitions: inline in a header-only build, else compiled once in src/hympo_kernels.cpp
// (core/linkage.hpp).

HYMPO_DEF const char* kind_name(std::uint32_t k) {
  switch (k) {
    case 1:
      return "checkpoint";
    case 2:
      return "policy";
    case 3:
      return "chunk";
    case 4:
      return "params";
    default:
      return "unknown";
  }
}

HYMPO_DEF std::string seal(Kind kind, const std::string& payload, std::uint32_t version) {
  Writer w;
  w.bytes(kMagic, sizeof kMagic);
  w.put<std::uint32_t>(version ? version : format_version(kind));
  w.put<std::uint32_t>(static_cast<std::uint32_t>(kind));
  w.put<std::uint32_t>(kByteOrderMark);
  w.put<std::uint32_t>(0);
  w.put<std::uint64_t>(payload.size());
  w.put<std::uint64_t>(fnv1a64(payload.data(), payload.size()));
  w.bytes(payload.data(), payload.size());
  return std::move(w.data());
}

HYMPO_DEF double mlp_weight_count(double in, const std::vector<Index>& hidden, double out) {
  double n = 0, prev = in;
  for (Index h : hidden) {
    n += prev * static_cast<double>(h);
    prev = static_cast<double>(h);
  }
  return n + prev * out;
}

HYMPO_DEF std::string_view unseal(std::string_view file, Kind kind, const std::string& path,
                                  std::uint32_t* version_out) {
  const std::string ctx = "hympo file " + path;
  if (file.size() < kHeaderBytes)
    throw CheckpointError(ctx + ": " + std::to_string(file.size()) + " bytes, shorter than the " +
                          std::to_string(kHeaderBytes) + "-byte header (truncated or not a hympo file)");
  if (std::memcmp(file.data(), kMagic, sizeof kMagic) != 0)
    throw CheckpointError(ctx + ": not a hympo file (bad magic)");
  Reader r(file.substr(8, kHeaderBytes - 8), ctx);
  const auto version = r.get<std::uint32_t>("version");
  const auto k = r.get<std::uint32_t>("kind");
  const auto bom = r.get<std::uint32_t>("byte order");
  r.get<std::uint32_t>("reserved");
  const auto size = r.get<std::uint64_t>("payload size");
  const auto sum = r.get<std::uint64_t>("checksum");
  if (bom != kByteOrderMark) throw CheckpointError(ctx + ": written on a machine of the other byte order");
  if (k != static_cast<std::uint32_t>(kind))
    throw CheckpointError(ctx + ": is a " + kind_name(k) + " file, expected a " +
                          kind_name(static_cast<std::uint32_t>(kind)) + " file");
  if (version < oldest_readable_version(kind) || version > format_version(kind))
    throw CheckpointError(
        ctx + ": " + kind_name(k) + " format version " + std::to_string(version) + ", this hympo reads version " +
        (oldest_readable_version(kind) < format_version(kind) ? std::to_string(oldest_readable_version(kind)) + " to "
                                                              : std::string()) +
        std::to_string(format_version(kind)) +
        (kind == Kind::checkpoint && version < format_version(kind)
             ? " (a checkpoint of an older hympo: train anew, or resume with the hympo that wrote it)"
             : ""));
  if (size != file.size() - kHeaderBytes)
    throw CheckpointError(ctx + ": payload of " + std::to_string(file.size() - kHeaderBytes) +
                          " bytes, the header says " + std::to_string(size) + " (truncated or appended to)");
  const std::string_view payload = file.substr(kHeaderBytes);
  if (fnv1a64(payload.data(), payload.size()) != sum) throw CheckpointError(ctx + ": checksum mismatch (corrupt file)");
  if (version_out) *version_out = version;
  return payload;
}

HYMPO_DEF void remove_stale_temporaries(const std::filesystem::path& dir, const std::string& prefix) {
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string pid = name.substr(prefix.size());
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos || pid.size() > 9) continue;
    const long p = std::stol(pid);
    if (p == static_cast<long>(::getpid())) continue;
    if (::kill(static_cast<pid_t>(p), 0) != 0 && errno == ESRCH) std::filesystem::remove(it->path(), ec);
  }
}

HYMPO_DEF void atomic_write(const std::string& path, const std::string& bytes) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string prefix = "." + target.filename().string() + ".tmp.";
  const std::string tmp = (dir / (prefix + std::to_string(::getpid()))).string();
  remove_stale_temporaries(dir, prefix);
  auto fail = [&](const std::string& what, int err) {
    ::unlink(tmp.c_str());
    throw IoError("saving " + path + ": " + what + ": " + std::strerror(err));
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError("saving " + path + ": cannot create " + tmp + ": " + std::strerror(errno));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd);
      fail("write", e);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    fail("fsync", e);
  }
  if (::close(fd) != 0) fail("close", errno);
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail("rename", errno);
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);  // best effort: the rename is durable once the directory is
    ::close(dfd);
  }
}

HYMPO_DEF std::string read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw IoError("cannot read " + path + ": it is a directory, not a file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError("cannot open " + path + ": " + std::strerror(errno));
  std::string bytes(kHeaderBytes, '\0');
  f.read(bytes.data(), static_cast<std::streamsize>(kHeaderBytes));
  bytes.resize(static_cast<std::size_t>(f.gcount()));
  if (f.bad()) throw IoError("cannot read " + path);
  if (bytes.size() < kHeaderBytes || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) return bytes;
  std::uint64_t size = 0;
  std::memcpy(&size, bytes.data() + 24, sizeof size);
  constexpr std::uint64_t max_payload = std::uint64_t{1} << 40;  // 1 TiB: a replay of 2^40 slots is refused anyway
  if (size > max_payload)
    throw CheckpointError("hympo file " + path + ": the header states a payload of " + std::to_string(size) +
                          " bytes (corrupt)");
  std::size_t want = static_cast<std::size_t>(size) + 1, done = kHeaderBytes;
  bytes.resize(kHeaderBytes + want);
  while (want > 0 && f) {
    f.read(bytes.data() + done, static_cast<std::streamsize>(std::min<std::size_t>(want, std::size_t{1} << 26)));
    const auto n = static_cast<std::size_t>(f.gcount());
    done += n;
    want -= n;
    if (n == 0) break;
  }
  if (f.bad()) throw IoError("cannot read " + path);
  bytes.resize(done);
  return bytes;
}

#endif  // HYMPO_HEADER_DEFINITIONS

}  // namespace hympo::io
