// SPDX-License-Identifier: Apache-2.0
// The registry of the spaces a module was built with: one Entry per space, with the factories
// that make, load and run its agents and recognise its C++ environments. Each space's Entry can
// be made in a translation unit of its own (cmake/hympo_python.cmake), so that the spaces
// compile in parallel.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "agent.hpp"

namespace hympo_python {

struct Entry {
  int continuous;  ///< -1: DynamicSpace, the entry for every space no other entry has
  std::vector<int> choices;
  std::string signature;
  std::function<std::unique_ptr<AnyAgent>(const hympo::EnvSpec&, const hympo::AgentConfig&, std::uint64_t)> make;
  std::function<std::unique_ptr<AnyAgent>(const std::string&)> load;
  std::function<std::unique_ptr<AnyRunner>(const std::string&)> runner;
  std::function<bool(py::handle, hympo::EnvSpec&)> native_spec;  ///< a C++ environment of this space?
};

template <class Sp>
Entry entry() {
  return Entry{
      hympo::is_dynamic_space<Sp> ? -1 : Sp::continuous_dims,
      choices_of<Sp>(),
      [] {
        if constexpr (hympo::is_dynamic_space<Sp>)
          return std::string("any");
        else
          return hympo::space_signature<Sp>();
      }(),
      [](const hympo::EnvSpec& s, const hympo::AgentConfig& c, std::uint64_t seed) -> std::unique_ptr<AnyAgent> {
        return std::make_unique<AgentImpl<Sp>>(s, c, seed);
      },
      [](const std::string& path) -> std::unique_ptr<AnyAgent> {
        return std::make_unique<AgentImpl<Sp>>(hympo::Agent<PyEnv<Sp>>::load(path));
      },
      [](const std::string& path) -> std::unique_ptr<AnyRunner> { return std::make_unique<RunnerImpl<Sp>>(path); },
      [](py::handle h, hympo::EnvSpec& spec) {
        NativeHooks<Sp> k;
        for (const auto& probe : native_probes<Sp>())
          if (probe(h, k)) {
            spec = k.spec();
            return true;
          }
        return false;
      }};
}

inline std::string supported_text(const std::vector<Entry>& reg) {
  std::string s;
  for (const auto& e : reg)
    s += "\n  " + (e.continuous < 0 ? std::string("any other (run-time sized)") : shape_text(e.continuous, e.choices));
  return s;
}

/// The entry for an agent of this shape: the compiled space, else the run-time-sized one.
inline const Entry* find_entry(const std::vector<Entry>& reg, int continuous, const std::vector<int>& choices) {
  const Entry* any = nullptr;
  for (const auto& e : reg) {
    if (e.continuous == continuous && e.choices == choices) return &e;
    if (e.continuous < 0) any = &e;
  }
  return any;
}

// Tries each registered space; a file of another space is skipped, any other error is raised.
template <class R, class F>
R load_any(const std::vector<Entry>& reg, const std::string& path, F&& f) {
  std::string sig;
  for (const auto& e : reg) {
    try {
      return f(e);
    } catch (const hympo::CheckpointError& err) {
      const std::string what = err.what();
      const auto at = what.find("was written for action space \"");
      if (at == std::string::npos) throw;
      sig = what.substr(at + 30, what.find('"', at + 30) - at - 30);
    }
  }
  throw hympo::CheckpointError(path + ": written for action space \"" + sig +
                               "\", which this module was not built with; it has:" + supported_text(reg) +
                               "\n(build a module with it: hympo_add_python_module in CMake, docs/python.md)");
}

/// The entries of spaces `Spaces...`, made in one translation unit.
template <class... Spaces>
std::vector<Entry> entries() {
  return {entry<Spaces>()...};
}

}  // namespace hympo_python
