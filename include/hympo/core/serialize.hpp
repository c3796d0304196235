/// @file serialize.hpp
/// Binary serialisation: a writer and a bounds-checked reader (every length is checked
/// against what is left, errors name the file and the field), plain values with names, RNG
/// and Adam states, and the FNV-1a 64 checksum. The sealed file around a payload is file.hpp.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "hympo/core/error.hpp"
#include "hympo/core/types.hpp"

namespace hympo {

/// A checkpoint or policy file that cannot be used: truncated, corrupt (checksum), of another
/// format version, kind or action space, or with data inconsistent with the agent.
class CheckpointError : public Error {
 public:
  using Error::Error;
};

/// A file-system operation failed (the message names the file and the system's reason).
class IoError : public Error {
 public:
  using Error::Error;
};

namespace io {

/// FNV-1a, 64 bit.
inline std::uint64_t fnv1a64(const char* data, std::size_t n, std::uint64_t h = 0xcbf29ce484222325ull) {
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 0x100000001b3ull;
  }
  return h;
}

/// Appends values to a byte string.
class Writer {
 public:
  template <class T>
  requires std::is_trivially_copyable_v<T>
  void put(const T& v) { bytes(&v, sizeof(T)); }
  void bytes(const void* p, std::size_t n) {
    if (n > 0) buf_.append(static_cast<const char*>(p), n);
  }
  void str(const std::string& s) {
    put<std::uint64_t>(s.size());
    bytes(s.data(), s.size());
  }
  /// rows, cols, then the coefficients in column-major order.
  template <class Derived>
  void matrix(const Eigen::DenseBase<Derived>& m) {
    using T = typename Derived::Scalar;
    put<std::int64_t>(m.rows());
    put<std::int64_t>(m.cols());
    put<std::uint32_t>(sizeof(T));
    const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> tmp = m;  // plain, column-major
    bytes(tmp.data(), sizeof(T) * static_cast<std::size_t>(tmp.size()));
  }
  const std::string& data() const { return buf_; }
  std::string& data() { return buf_; }

 private:
  std::string buf_;
};

/// Reads values back, checking every length against what is left; errors name the file and
/// the field being read.
class Reader {
 public:
  Reader(std::string_view data, std::string context) : d_(data), ctx_(std::move(context)) {}

  template <class T>
  requires std::is_trivially_copyable_v<T> T get(const char* field) {
    T v;
    bytes(&v, sizeof(T), field);
    return v;
  }
  void bytes(void* p, std::size_t n, const char* field) {
    if (n > d_.size() - pos_) fail_truncated(field);
    if (n == 0) return;
    std::memcpy(p, d_.data() + pos_, n);
    pos_ += n;
  }
  std::string str(const char* field, std::size_t max_len = 1 << 20) {
    const auto n = get<std::uint64_t>(field);
    if (n > max_len || n > d_.size() - pos_)
      fail(std::string(field) + " has an impossible length " + std::to_string(n));
    std::string s(d_.data() + pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return s;
  }
  /// Reads a matrix written by Writer::matrix into `m`, which must already have the expected
  /// dimensions (the agent's layout): a file of another layout is an error, not a resize.
  template <class M>
  void matrix(M& m, const char* field) {
    using T = typename M::Scalar;
    const auto rows = get<std::int64_t>(field), cols = get<std::int64_t>(field);
    const auto size = get<std::uint32_t>(field);
    if (size != sizeof(T))
      fail(std::string(field) + " is stored with " + std::to_string(size) + "-byte scalars, expected " +
           std::to_string(sizeof(T)));
    if (rows != m.rows() || cols != m.cols())
      fail(std::string(field) + " is " + std::to_string(rows) + " x " + std::to_string(cols) + ", expected " +
           std::to_string(m.rows()) + " x " + std::to_string(m.cols()));
    Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> tmp(rows, cols);
    bytes(tmp.data(), sizeof(T) * static_cast<std::size_t>(tmp.size()), field);
    m = tmp;
  }
  /// Like matrix(), for a destination whose size comes from the file (bounded by `max_size`).
  template <class M>
  void matrix_resize(M& m, const char* field, std::int64_t max_size) {
    using T = typename M::Scalar;
    const auto rows = get<std::int64_t>(field), cols = get<std::int64_t>(field);
    const auto size = get<std::uint32_t>(field);
    if (size != sizeof(T)) fail(std::string(field) + " has the wrong scalar size");
    if (rows < 0 || cols < 0 || (cols > 0 && rows > max_size / std::max<std::int64_t>(cols, 1)) ||
        rows * cols > max_size)
      fail(std::string(field) + " has impossible dimensions " + std::to_string(rows) + " x " + std::to_string(cols));
    if ((M::RowsAtCompileTime != Eigen::Dynamic && rows != M::RowsAtCompileTime) ||
        (M::ColsAtCompileTime != Eigen::Dynamic && cols != M::ColsAtCompileTime))
      fail(std::string(field) + " does not have the fixed dimension of this build");
    m.resize(rows, cols);
    bytes(m.data(), sizeof(T) * static_cast<std::size_t>(rows * cols), field);
  }
  /// Bytes not read yet.
  std::size_t remaining() const { return d_.size() - pos_; }
  /// Fails unless at least `n` bytes are left: checked before allocating what a file asks
  /// for (a network of its stated shape), so a forged size cannot request unbounded memory.
  void need(double n, const std::string& what) const {
    if (!(n <= static_cast<double>(remaining())))
      fail("is too short for " + what + " (" + std::to_string(n) + " bytes needed, " + std::to_string(remaining()) +
           " left; truncated or corrupt)");
  }
  void expect_end() const {
    if (pos_ != d_.size()) fail(std::to_string(d_.size() - pos_) + " unexpected bytes after the last field");
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw CheckpointError(ctx_ + ": " + what + " (at byte " + std::to_string(pos_) + ")");
  }
  /// Out of line and cold: inlined into every get<T>(), g++ 12 reported a false -Warray-bounds
  /// on the message's std::string concatenation (at -O1, in hympo_mpi_train).
  [[noreturn, gnu::noinline, gnu::cold]] void fail_truncated(const char* field) const {
    std::string m = "ends inside ";
    m += field;
    m += " (truncated?)";
    fail(m);
  }
  const std::string& context() const { return ctx_; }

 private:
  std::string_view d_;
  std::size_t pos_ = 0;
  std::string ctx_;
};

/// Plain values with a field name in errors: booleans, integers (stored as int64, range-checked
/// on reading), doubles, index lists and lists of probability rows.
namespace detail {
inline void put_value(Writer& w, bool x) { w.put<std::uint8_t>(x ? 1 : 0); }
inline void put_value(Writer& w, int x) { w.put<std::int64_t>(x); }
inline void put_value(Writer& w, long x) { w.put<std::int64_t>(x); }
inline void put_value(Writer& w, long long x) { w.put<std::int64_t>(static_cast<std::int64_t>(x)); }
inline void put_value(Writer& w, double x) { w.put<double>(x); }
inline void put_value(Writer& w, const std::vector<Index>& v) {
  w.put<std::uint64_t>(v.size());
  for (Index x : v) w.put<std::int64_t>(x);
}
inline void put_value(Writer& w, const std::vector<std::vector<double>>& v) {
  w.put<std::uint64_t>(v.size());
  for (const auto& row : v) {
    w.put<std::uint64_t>(row.size());
    for (double x : row) w.put<double>(x);
  }
}

inline void get_value(Reader& r, bool& x, const char* f) {
  const auto b = r.get<std::uint8_t>(f);
  if (b > 1) r.fail(std::string(f) + " is not a boolean");
  x = b != 0;
}
template <class I>
requires std::is_integral_v<I>
void get_value(Reader& r, I& x, const char* f) {
  const auto v = r.get<std::int64_t>(f);
  if (v < static_cast<std::int64_t>(std::numeric_limits<I>::min()) ||
      v > static_cast<std::int64_t>(std::numeric_limits<I>::max()))
    r.fail(std::string(f) + " is out of range");
  x = static_cast<I>(v);
}
inline void get_value(Reader& r, double& x, const char* f) { x = r.get<double>(f); }
inline void get_value(Reader& r, std::vector<Index>& v, const char* f) {
  const auto n = r.get<std::uint64_t>(f);
  if (n > 4096) r.fail(std::string(f) + " has an impossible length");
  v.resize(static_cast<std::size_t>(n));
  for (auto& x : v) x = r.get<std::int64_t>(f);
}
inline void get_value(Reader& r, std::vector<std::vector<double>>& v, const char* f) {
  const auto n = r.get<std::uint64_t>(f);
  if (n > 4096) r.fail(std::string(f) + " has an impossible length");
  v.resize(static_cast<std::size_t>(n));
  for (auto& row : v) {
    const auto k = r.get<std::uint64_t>(f);
    if (k > 1 << 16) r.fail(std::string(f) + " has an impossible row length");
    row.resize(static_cast<std::size_t>(k));
    for (double& x : row) x = r.get<double>(f);
  }
}
}  // namespace detail

/// An Rng's state, field by field (no padding bytes in the file).
template <class W, class G>
void put_rng(W& w, const G& rng) {
  const auto& st = rng.state();
  for (auto x : st.s) w.template put<std::uint64_t>(x);
  w.template put<double>(st.spare);
  w.template put<std::uint8_t>(st.has_spare ? 1 : 0);
}
template <class R, class G>
void get_rng(R& r, G& rng) {
  auto st = rng.state();
  for (auto& x : st.s) x = r.template get<std::uint64_t>("rng state");
  st.spare = r.template get<double>("rng spare");
  const auto h = r.template get<std::uint8_t>("rng flag");
  if (h > 1) r.fail("corrupt rng state");
  // xoshiro256** never reaches the all-zero state and emits only zeros from it (uniform_int
  // would then reject for ever): a file that holds it was not written by a generator.
  if (st.s[0] == 0 && st.s[1] == 0 && st.s[2] == 0 && st.s[3] == 0)
    r.fail("corrupt rng state: all four state words are zero, which no generator reaches");
  if (!std::isfinite(st.spare)) r.fail("corrupt rng state: the spare normal is not finite");
  st.has_spare = h != 0;
  rng.set_state(st);
}
/// An Adam optimizer's moments and step count.
template <class W, class A>
void put_adam(W& w, const A& a) {
  w.template put<std::int64_t>(a.steps());
  w.matrix(a.first_moment());
  w.matrix(a.second_moment());
}
template <class R, class A>
void get_adam(R& r, A& a, const char* field) {
  const auto t = r.template get<std::int64_t>(field);
  if (t < 0 || t > (std::int64_t{1} << 62)) r.fail(std::string(field) + ": impossible step count");
  auto m = a.first_moment();
  auto v = a.second_moment();
  r.matrix(m, field);
  r.matrix(v, field);
  a.set_state(m, v, t);
}

}  // namespace io
}  // namespace hympo
