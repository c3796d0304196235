// SPDX-License-Identifier: Apache-2.0
// AgentConfig and TrainOptions <-> JSON: the --config FILE.json of the experiment programs and
// the examples. Optional: it needs nlohmann-json (Debian: nlohmann-json3-dev), hympo.hpp does not
// include it, and CMake's hympo::json links it. Both structs are walked with
// hympo::visit_fields, the one list of their fields. A configuration file is one object with the
// AgentConfig fields (nested as in C++: {"mpo": {"epsilon": 0.1}, "batch_size": 64}, or with
// dotted keys: {"mpo.epsilon": 0.1}; a field given both ways is an error) and the run options
// (TrainOptions: eval_every, eval_episodes, threaded, learner_threads ...). Reading is strict: an
// unknown key, a value of the wrong type (a string, 1.5 for an integer field), an integer out of
// range are errors naming the key, so a typo never silently trains with defaults.
#pragma once

#include <nlohmann/json.hpp>

#include "hympo/agent/config.hpp"
#include "hympo/agent/options.hpp"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

namespace hympo {

namespace detail {
using nlohmann::json;

inline std::vector<std::string> split_path(const std::string& name) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t dot; (dot = name.find('.', start)) != std::string::npos; start = dot + 1)
    parts.push_back(name.substr(start, dot - start));
  parts.push_back(name.substr(start));
  return parts;
}
inline json& at_path(json& j, const std::string& name) {
  json* p = &j;
  for (const auto& part : split_path(name)) p = &(*p)[part];
  return *p;
}
inline const json* find_path(const json& j, const std::string& name) {
  const json* p = &j;
  for (const auto& part : split_path(name)) {
    if (!p->is_object() || !p->contains(part)) return nullptr;
    p = &(*p)[part];
  }
  return p;
}
[[noreturn]] inline void config_key_error(const std::string& key, const std::string& why) {
  throw hympo::ConfigError("config key \"" + key + "\": " + why);
}
template <class T>
void read_value(const json& v, const std::string& key, T& out) {
  if constexpr (std::is_same_v<T, bool>) {
    if (!v.is_boolean()) config_key_error(key, "expected true or false, got " + v.dump());
    out = v.get<bool>();
  } else if constexpr (std::is_integral_v<T>) {
    if (!v.is_number_integer()) config_key_error(key, "expected an integer, got " + v.dump());
    if (v.is_number_unsigned()) {
      const auto u = v.get<std::uint64_t>();
      if (u > static_cast<std::uint64_t>(std::numeric_limits<T>::max()))
        config_key_error(key, v.dump() + " is out of range");
      out = static_cast<T>(u);
    } else {
      const auto i = v.get<std::int64_t>();
      if (i < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
          i > static_cast<std::int64_t>(std::numeric_limits<T>::max()))
        config_key_error(key, v.dump() + " is out of range");
      out = static_cast<T>(i);
    }
  } else if constexpr (std::is_floating_point_v<T>) {
    if (!v.is_number()) config_key_error(key, "expected a number, got " + v.dump());
    out = v.get<double>();
  } else {  // lists
    if (!v.is_array()) config_key_error(key, "expected a list, got " + v.dump());
    out.clear();
    for (std::size_t i = 0; i < v.size(); ++i) {
      typename T::value_type x{};
      read_value(v[i], key + "[" + std::to_string(i) + "]", x);
      out.push_back(x);
    }
  }
}
// `in` with every dotted key ("mpo.epsilon") moved into nested objects; a key given twice (as
// "mpo.epsilon" and as {"mpo": {"epsilon"}}) is an error naming it.
inline json expand_dotted(const json& in, const std::string& path = "") {
  if (!in.is_object()) return in;
  json out = json::object();
  for (auto it = in.begin(); it != in.end(); ++it) {
    const auto parts = split_path(it.key());
    json* p = &out;
    std::string key = path;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      key += (key.empty() ? "" : ".") + parts[i];
      if (parts[i].empty()) config_key_error(key, "has an empty part");
      if (i + 1 < parts.size()) {
        json& next = (*p)[parts[i]];
        if (next.is_null()) next = json::object();
        if (!next.is_object()) config_key_error(key, "is given twice (as a value and as a group)");
        p = &next;
        continue;
      }
      json value = expand_dotted(it.value(), key);
      json& slot = (*p)[parts[i]];
      if (slot.is_null()) {
        slot = std::move(value);
      } else if (slot.is_object() && value.is_object()) {  // {"mpo.x": 1, "mpo": {"y": 2}}
        for (auto v = value.begin(); v != value.end(); ++v) {
          if (slot.contains(v.key())) config_key_error(key + "." + v.key(), "is given twice");
          slot[v.key()] = v.value();
        }
      } else {
        config_key_error(key, "is given twice");
      }
    }
  }
  return out;
}
// Every leaf key of `in` (objects are walked, anything else is a leaf) must be a known field.
inline void check_keys(const json& in, const std::string& path, const std::set<std::string>& known,
                       const std::set<std::string>& groups) {
  if (!in.is_object()) config_key_error(path, "must be an object");
  for (auto it = in.begin(); it != in.end(); ++it) {
    const std::string key = path.empty() ? it.key() : path + "." + it.key();
    if (known.count(key)) continue;
    if (groups.count(key)) {
      check_keys(it.value(), key, known, groups);
      continue;
    }
    throw hympo::ConfigError("config key \"" + key + "\" is not an AgentConfig or TrainOptions field");
  }
}
}  // namespace detail

using Json = nlohmann::json;

/// The JSON form of a configuration (what a program's --out/config.json holds).
inline Json config_to_json(const hympo::AgentConfig& c, const hympo::TrainOptions& o = {}) {
  Json j = Json::object();
  hympo::visit_fields(c, [&](const std::string& name, const auto& x) { detail::at_path(j, name) = x; });
  hympo::visit_fields(o, [&](const std::string& name, const auto& x) { detail::at_path(j, name) = x; });
  return j;
}

/// `cfg` and `opts` with the keys of `in` applied (strict), then validated.
inline void config_from_json(const Json& given, hympo::AgentConfig& cfg, hympo::TrainOptions& opts) {
  if (!given.is_object()) detail::config_key_error("", "a configuration must be a JSON object");
  const Json in = detail::expand_dotted(given);
  std::set<std::string> known, groups;
  auto note = [&](const std::string& name, const auto&) {
    known.insert(name);
    const auto parts = detail::split_path(name);
    std::string g;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) groups.insert(g += (i ? "." : "") + parts[i]);
  };
  hympo::visit_fields(cfg, note);
  hympo::visit_fields(opts, note);
  detail::check_keys(in, "", known, groups);
  auto read = [&](const std::string& name, auto& x) {
    if (const Json* v = detail::find_path(in, name)) detail::read_value(*v, name, x);
  };
  hympo::visit_fields(cfg, read);
  hympo::visit_fields(opts, read);
  cfg.validate();
  opts.validate();
}

/// `cfg` and `opts` with the JSON file at `path` applied (config_from_json).
inline void load_config(const std::string& path, hympo::AgentConfig& cfg, hympo::TrainOptions& opts) {
  std::ifstream f(path);
  if (!f) throw hympo::ConfigError("--config: cannot open " + path);
  Json in;
  // Strict beyond the parser: a key given twice in one object (the parser keeps the last one
  // silently) and nesting deeper than any configuration has are errors, before anything is read.
  constexpr int max_depth = 32;
  std::vector<std::set<std::string>> keys;  // the keys of each open object
  auto check = [&](int depth, Json::parse_event_t event, Json& parsed) {
    if (depth > max_depth)
      throw hympo::ConfigError("--config " + path + ": nested deeper than " + std::to_string(max_depth) +
                               " levels; a configuration needs 3");
    if (event == Json::parse_event_t::object_start) keys.emplace_back();
    if (event == Json::parse_event_t::object_end && !keys.empty()) keys.pop_back();
    if (event == Json::parse_event_t::key && !keys.empty() && !keys.back().insert(parsed.get<std::string>()).second)
      throw hympo::ConfigError("--config " + path + ": key \"" + parsed.get<std::string>() +
                               "\" is given twice in one object");
    return true;
  };
  try {
    in = Json::parse(f, check);
  } catch (const Json::exception& e) {
    throw hympo::ConfigError("--config " + path + ": " + e.what());
  }
  config_from_json(in, cfg, opts);
}

}  // namespace hympo
