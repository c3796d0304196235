/// @file parameters.hpp
/// Flat parameter storage. Every layer reserves a range of one network's flat parameter vector
/// (`ParamLayout`), so copying a network into its target network, stepping Adam over all of it
/// and writing it to a checkpoint are each one contiguous operation.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <istream>
#include <ostream>
#include <span>
#include <string>

#include "hympo/core/error.hpp"
#include "hympo/core/types.hpp"

namespace hympo::nn {

/// Hands out consecutive ranges of a flat parameter vector at construction time.
struct ParamLayout {
  Index size = 0;
  Index reserve(Index n) {
    const Index off = size;
    size += n;
    return off;
  }
};

/// A network's parameters and their gradients, both flat.
template <class S>
struct Parameters {
  VectorXT<S> value;
  VectorXT<S> grad;

  Parameters() = default;
  explicit Parameters(const ParamLayout& layout)
      : value(VectorXT<S>::Zero(layout.size)), grad(VectorXT<S>::Zero(layout.size)) {}

  Index size() const { return value.size(); }
  void zero_grad() { grad.setZero(); }

  /// Copies the values of another network of the same layout (e.g. into a target network).
  void copy_values_from(const Parameters& other) {
    hympo::detail::check_dim("Parameters::copy_values_from", "source parameters", other.size(), size());
    value = other.value;
  }

  std::span<const S> view() const { return {value.data(), static_cast<std::size_t>(value.size())}; }
  std::span<S> view() { return {value.data(), static_cast<std::size_t>(value.size())}; }

  /// Writes the count and the values (native byte order; io/ adds headers and checksums).
  void write(std::ostream& os) const {
    const std::int64_t n = value.size();
    os.write(reinterpret_cast<const char*>(&n), sizeof n);
    os.write(reinterpret_cast<const char*>(value.data()), static_cast<std::streamsize>(n * sizeof(S)));
  }
  /// Reads what write() wrote; throws DimensionError on a size mismatch or a short read, in
  /// which case the values are unchanged.
  void read(std::istream& is) {
    std::int64_t n = -1;
    is.read(reinterpret_cast<char*>(&n), sizeof n);
    if (!is || n != value.size())
      throw DimensionError("Parameters::read: stored parameter count " + std::to_string(n) + ", network has " +
                           std::to_string(value.size()));
    VectorXT<S> tmp(value.size());
    is.read(reinterpret_cast<char*>(tmp.data()), static_cast<std::streamsize>(n * sizeof(S)));
    if (!is) throw DimensionError("Parameters::read: stream ended inside the parameter values");
    value = tmp;
  }
};

}  // namespace hympo::nn
