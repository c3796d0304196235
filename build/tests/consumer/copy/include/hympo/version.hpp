/// @file version.hpp
/// hympo's version; CMake's project() version must match.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#define HYMPO_VERSION_MAJOR 0
#define HYMPO_VERSION_MINOR 1
#define HYMPO_VERSION_PATCH 0

namespace hympo {
inline constexpr int version_major = HYMPO_VERSION_MAJOR;
inline constexpr int version_minor = HYMPO_VERSION_MINOR;
inline constexpr int version_patch = HYMPO_VERSION_PATCH;
}  // namespace hympo
