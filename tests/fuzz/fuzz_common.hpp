// SPDX-License-Identifier: Apache-2.0
// Shared by the fuzz targets. An input's first byte picks how the rest is used:
//   even: the rest is a whole file (header, checksum and all): exercises the container checks;
//   odd:  the rest is a payload, sealed here with a correct header and checksum: exercises
//         the field-by-field loader behind it, which random bytes would never reach through
//         the checksum.
#pragma once

#include <hympo/hympo.hpp>

#include <cstddef>
#include <cstdint>
#include <string>

namespace fuzz {

inline std::string file_of(const std::uint8_t* data, std::size_t size, hympo::io::Kind kind) {
  if (size == 0) return {};
  const std::string rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  return (data[0] & 1) ? hympo::io::seal(kind, rest) : rest;
}

}  // namespace fuzz
