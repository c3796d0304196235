/// @file checkpoint.hpp
/// The parts of a checkpoint that are not a component's own state: the environment's spec and
/// the AgentConfig, written field by field with their names so that a file from another build
/// of the configuration fails with the field's name instead of loading garbage.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "hympo/agent/config.hpp"
#include "hympo/core/types.hpp"
#include "hympo/env/env.hpp"
#include "hympo/io/binary.hpp"

namespace hympo::io {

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
  if (v < static_cast<std::int64_t>(std::numeric_limits<I>::min()) || v > static_cast<std::int64_t>(std::numeric_limits<I>::max()))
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

inline void put_spec(Writer& w, const EnvSpec& s) {
  w.str(s.name);
  w.put<std::int64_t>(s.observation_dims);
  w.matrix(s.action_low);
  w.matrix(s.action_high);
  detail::put_value(w, s.initial_probs);
}

inline EnvSpec get_spec(Reader& r) {
  EnvSpec s;
  s.name = r.str("environment name", 4096);
  s.observation_dims = r.get<std::int64_t>("observation size");
  if (s.observation_dims < 1 || s.observation_dims > (1 << 24)) r.fail("impossible observation size");
  r.matrix_resize(s.action_low, "action low bounds", 1 << 16);
  r.matrix_resize(s.action_high, "action high bounds", 1 << 16);
  detail::get_value(r, s.initial_probs, "initial probabilities");
  return s;
}

inline void put_config(Writer& w, const AgentConfig& c) {
  visit_config_fields(c, [&](const std::string& name, const auto& x, bool) {
    w.str(name);
    detail::put_value(w, x);
  });
}

inline AgentConfig get_config(Reader& r) {
  AgentConfig c;
  visit_config_fields(c, [&](const std::string& name, auto& x, bool) {
    const std::string got = r.str("configuration field name", 256);
    if (got != name) r.fail("configuration field \"" + got + "\" where \"" + name + "\" was expected (another hympo version?)");
    detail::get_value(r, x, name.c_str());
  });
  return c;
}

/// Each field's serialised value, in visiting order.
inline std::vector<std::string> field_values(const AgentConfig& c) {
  std::vector<std::string> v;
  visit_config_fields(c, [&](const std::string&, const auto& x, bool) {
    Writer one;
    detail::put_value(one, x);
    v.push_back(one.data());
  });
  return v;
}

/// `run` with the checkpoint's learning fields; CheckpointError names the first learning field
/// in which `run` differs from the checkpoint (an empty run policy.initial_probs takes the
/// checkpoint's, as a new agent takes its environment's prior).
inline AgentConfig merge_run_config(const Reader& r, const AgentConfig& saved, const AgentConfig& run) {
  AgentConfig cmp = run;
  if (cmp.policy.initial_probs.empty()) cmp.policy.initial_probs = saved.policy.initial_probs;
  const std::vector<std::string> a = field_values(saved), b = field_values(cmp);
  std::size_t k = 0;
  visit_config_fields(saved, [&](const std::string& name, const auto&, bool run_only) {
    if (!run_only && a[k] != b[k])
      r.fail("was trained with another " + name + " than the configuration given for the resumed run");
    ++k;
  });
  return cmp;  // learning fields equal to the checkpoint's, run fields and paths from `run`
}

}  // namespace hympo::io
