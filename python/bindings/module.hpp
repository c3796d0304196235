// SPDX-License-Identifier: Apache-2.0
// The module's contents: exception translation, the configuration classes, TrainResult,
// supported_spaces, observation_dims, Agent and PolicyRunner, over a registry of spaces.
#pragma once

#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include "config.hpp"
#include "registry.hpp"

namespace hympo_python {

struct PyRunner {
  std::unique_ptr<AnyRunner> r;
};

/// The Python Agent. One thread at a time: while Agent.train or Agent.evaluate runs (with the
/// GIL released), every call from another thread raises RuntimeError naming both, and from
/// the running call's own thread (its callback) a nested train does; act, save, evaluate and
/// export_policy run there (in threaded mode save parks the actor first). The flags are read
/// and written with the GIL held.
class PyAgent {
 public:
  PyAgent(std::unique_ptr<AnyAgent> a) : a_(std::move(a)) {}
  /// For `what` (e.g. "Agent.act"): the agent, or RuntimeError when another thread holds it.
  AnyAgent& get(const char* what) {
    check(what);
    return *a_;
  }
  const AnyAgent& get(const char* what) const {
    check(what);
    return *a_;
  }
  /// Immutable facts (space, sizes, config): any thread.
  const AnyAgent& facts() const { return *a_; }

  /// Holds the agent for a train or evaluate call.
  class Held {
   public:
    Held(PyAgent& a, const char* what) : a_(a) {
      a.check(what);
      if (a.busy_ && std::string_view(a.doing_) == "Agent.train" && std::string_view(what) == "Agent.train")
        throw std::runtime_error(
            "Agent.train: called from a callback of this agent's Agent.train; train calls "
            "cannot nest");
      outer_ = a.busy_;
      if (!outer_) {
        a.busy_ = true;
        a.owner_ = std::this_thread::get_id();
        a.doing_ = what;
      }
    }
    ~Held() {
      if (!outer_) a_.busy_ = false;
    }
    Held(const Held&) = delete;
    Held& operator=(const Held&) = delete;

   private:
    PyAgent& a_;
    bool outer_ = false;
  };

 private:
  void check(const char* what) const {
    if (busy_ && owner_ != std::this_thread::get_id())
      throw std::runtime_error(std::string(what) + ": this agent is running " + doing_ +
                               " on another thread; use an agent from one thread at a time");
  }
  std::unique_ptr<AnyAgent> a_;
  bool busy_ = false;
  std::thread::id owner_;
  const char* doing_ = "";
};

/// Defines the module over the spaces of `spaces` (copied: the classes refer to it for the
/// module's lifetime).
inline void define_module(py::module_& m, const std::vector<Entry>& spaces) {
  static const std::vector<Entry> registry = spaces;
  m.doc() = "hympo: Hybrid MPO (continuous and discrete actions) from Python";

  static py::exception<hympo::EnvironmentError> env_error(m, "EnvironmentError", PyExc_RuntimeError);
  static py::exception<hympo::CheckpointError> ckpt_error(m, "CheckpointError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const hympo::ConfigError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const hympo::DimensionError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const hympo::EnvironmentError& e) {
      env_error(e.what());
    } catch (const hympo::CheckpointError& e) {
      ckpt_error(e.what());
    } catch (const hympo::IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });

  bind_config<hympo::AgentConfig>(m, "AgentConfig",
                                  "What an agent learns with (saved in checkpoints); fields as in C++")
      .def_static("small", &hympo::AgentConfig::small, "the CPU preset for small tasks (64x64 networks)");
  bind_config<hympo::TrainOptions>(m, "TrainOptions", "How a train() call runs (eval_every, threaded, ...)");

  py::class_<hympo::TrainResult>(m, "TrainResult")
      .def_readonly("env_steps", &hympo::TrainResult::env_steps)
      .def_readonly("learner_steps", &hympo::TrainResult::learner_steps)
      .def_readonly("rate_limited", &hympo::TrainResult::rate_limited)
      .def_readonly("episodes", &hympo::TrainResult::episodes)
      .def_readonly("total_env_steps", &hympo::TrainResult::total_env_steps)
      .def_readonly("total_episodes", &hympo::TrainResult::total_episodes)
      .def_readonly("wall_s", &hympo::TrainResult::wall_s)
      .def_readonly("train_return", &hympo::TrainResult::train_return)
      .def_readonly("eval_return", &hympo::TrainResult::eval_return)
      .def_readonly("stopped_by_callback", &hympo::TrainResult::stopped_by_callback)
      .def_property_readonly("evals",
                             [](const hympo::TrainResult& r) {
                               py::list l;
                               for (const auto& e : r.evals) l.append(py::make_tuple(e.env_steps, e.mean_return));
                               return l;
                             })
      .def("__repr__", [](const hympo::TrainResult& r) {
        std::ostringstream s;
        s << "TrainResult(eval_return=" << r.eval_return << ", train_return=" << r.train_return
          << ", env_steps=" << r.env_steps << ", learner_steps=" << r.learner_steps << ", episodes=" << r.episodes
          << ", wall_s=" << r.wall_s << ")";
        return s.str();
      });

  m.def(
      "supported_spaces",
      [] {
        py::list l;
        for (const auto& e : registry)
          if (e.continuous >= 0) l.append(py::make_tuple(e.continuous, e.choices));
        return l;
      },
      "the (continuous, choices) shapes this module compiled; every other shape runs on the run-time-sized space, "
      "with the same results");
  m.def(
      "observation_dims", [](const py::object& space) { return observation_dims_of(space); }, py::arg("space"),
      "obs_dims for a gymnasium observation space (duck-typed): a Box's size, or the sum over a Dict's or "
      "Tuple's spaces; Dict and Tuple observations are flattened like gymnasium.spaces.flatten (a Dict in "
      "sorted key order)");

  // The agent for an action space: the module's compiled space of that shape, else the
  // run-time-sized one (every module has it), which gives the same bits.
  auto make_agent = [](hympo::Index obs_dims, int continuous, const std::vector<int>& choices, std::vector<double> low,
                       std::vector<double> high, const hympo::AgentConfig& config, std::uint64_t seed,
                       const std::string& name) {
    const Entry* found = find_entry(registry, continuous, choices);
    if (!found)
      throw hympo::ConfigError("hympo.Agent: the action space " + shape_text(continuous, choices) +
                               " is not in this module; it has:" + supported_text(registry) +
                               "\nAdd it with hympo_add_python_module(... SPACES ...) in CMake (docs/python.md).");
    if (low.empty() && continuous > 0) low.assign(static_cast<std::size_t>(continuous), -1.0);
    if (high.empty() && continuous > 0) high.assign(static_cast<std::size_t>(continuous), 1.0);
    if (static_cast<int>(low.size()) != continuous || static_cast<int>(high.size()) != continuous)
      throw hympo::ConfigError("hympo.Agent: low and high need " + std::to_string(continuous) +
                               " entries (one per continuous dim), got " + std::to_string(low.size()) + " and " +
                               std::to_string(high.size()));
    hympo::EnvSpec spec;
    spec.observation_dims = obs_dims;
    spec.name = name;
    spec.action_low.resize(continuous);
    spec.action_high.resize(continuous);
    for (int i = 0; i < continuous; ++i) {
      spec.action_low(i) = static_cast<Scalar>(low[static_cast<std::size_t>(i)]);
      spec.action_high(i) = static_cast<Scalar>(high[static_cast<std::size_t>(i)]);
    }
    spec.action_choices = choices;
    return PyAgent(found->make(spec, config, seed));
  };
  py::class_<PyAgent>(m, "Agent", "A Hybrid MPO agent for one action space")
      .def(py::init([make_agent](hympo::Index obs_dims, int continuous, std::vector<int> choices,
                                 std::vector<double> low, std::vector<double> high, const hympo::AgentConfig& config,
                                 std::uint64_t seed, std::string name) {
             return make_agent(obs_dims, continuous, choices, std::move(low), std::move(high), config, seed, name);
           }),
           py::arg("obs_dims"), py::arg("continuous") = 0, py::arg("choices") = std::vector<int>{},
           py::arg("low") = std::vector<double>{}, py::arg("high") = std::vector<double>{},
           py::arg("config") = hympo::AgentConfig::small(), py::arg("seed") = 1, py::arg("name") = "environment")
      .def(py::init([make_agent](const py::object& observation_space, const py::object& action_space,
                                 const hympo::AgentConfig& config, std::uint64_t seed, std::string name) {
             ActionLayout::Needs n;
             const ActionLayout l = ActionLayout::read(action_space, n);
             if (l.kind == ActionLayout::Kind::pair)
               throw py::type_error("hympo.Agent: " + py::repr(action_space).cast<std::string>() +
                                    " is not an action space hympo maps (Box, Discrete, MultiDiscrete, a Tuple or "
                                    "Dict of them, Tuple(Discrete(K), Tuple(Box, ...)) or OneOf)");
             return make_agent(observation_dims_of(observation_space), n.continuous, n.choices, n.low, n.high, config,
                               seed, name);
           }),
           py::arg("observation_space"), py::arg("action_space"), py::arg("config") = hympo::AgentConfig::small(),
           py::arg("seed") = 1, py::arg("name") = "environment",
           "an agent for gymnasium spaces: Box gives continuous dims (its bounds too), Discrete and MultiDiscrete "
           "categorical dims, Tuple and Dict combine them in their order, OneOf is a choice of branch plus each "
           "branch's parameters; actions go back to the environment in its space's structure")
      .def_static(
          "for_env",
          [](py::object env, const hympo::AgentConfig& config, std::uint64_t seed) {
            hympo::EnvSpec spec;
            for (const auto& e : registry)
              if (e.native_spec(env, spec)) return PyAgent(e.make(spec, config, seed));
            throw py::type_error(
                "Agent.for_env: " + py::repr(env).cast<std::string>() +
                " is not a C++ environment of this module's spaces (hympo.envs.*); for a Python environment give "
                "hympo.Agent(obs_dims=..., continuous=..., choices=..., low=..., high=...)");
          },
          py::arg("env"), py::arg("config") = hympo::AgentConfig::small(), py::arg("seed") = 1,
          "an agent for a C++ environment (hympo.envs.*): its observation size, action space and bounds")
      .def(
          "train",
          [](PyAgent& a, py::object env, std::int64_t steps, py::object eval_env, py::object callback,
             std::int64_t eval_every, int eval_episodes, double progress_seconds, bool threaded, int learner_threads,
             std::string csv_path) {
            hympo::TrainOptions o;
            o.eval_every = eval_every;
            o.eval_episodes = eval_episodes;
            o.progress_seconds = progress_seconds;
            o.threaded = threaded;
            o.learner_threads = learner_threads;
            o.csv_path = std::move(csv_path);
            const PyAgent::Held held(a, "Agent.train");
            return a.get("Agent.train").train(std::move(env), std::move(eval_env), steps, o, std::move(callback));
          },
          py::arg("env"), py::arg("steps"), py::arg("eval_env") = py::none(), py::arg("callback") = py::none(),
          py::arg("eval_every") = 1000, py::arg("eval_episodes") = 10, py::arg("progress_seconds") = 2.0,
          py::arg("threaded") = false, py::arg("learner_threads") = 0, py::arg("csv_path") = "",
          "trains for `steps` env steps; periodic evaluation on eval_env (none without it); callback(dict) -> "
          "True stops")
      .def(
          "evaluate",
          [](PyAgent& a, py::object env, int episodes) {
            const PyAgent::Held held(a, "Agent.evaluate");
            return a.get("Agent.evaluate").evaluate(std::move(env), episodes);
          },
          py::arg("env"), py::arg("episodes") = 50, "mean return of the policy mode over `episodes` episodes")
      .def(
          "act",
          [](PyAgent& a, const py::object& obs, const py::object& mask) { return a.get("Agent.act").act(obs, mask); },
          py::arg("obs"), py::arg("mask") = py::none(),
          "the policy mode: (continuous, discrete) arrays, for one observation or a batch (n, obs_dims); mask: "
          "None, or per observation one entry per choice of each categorical dimension (nonzero: valid), as in "
          "SB3-contrib's action_masks()")
      .def(
          "save", [](const PyAgent& a, const std::string& p) { a.get("Agent.save").save(p); }, py::arg("path"))
      .def(
          "export_policy",
          [](const PyAgent& a, const std::string& p) { a.get("Agent.export_policy").export_policy(p); },
          py::arg("path"))
      .def_static(
          "load",
          [](const std::string& path) {
            return PyAgent(
                load_any<std::unique_ptr<AnyAgent>>(registry, path, [&](const Entry& e) { return e.load(path); }));
          },
          py::arg("path"))
      .def_property_readonly("space", [](const PyAgent& a) { return a.facts().space(); })
      .def_property_readonly("obs_dims", [](const PyAgent& a) { return a.facts().spec().observation_dims; })
      .def_property_readonly("total_env_steps",
                             [](const PyAgent& a) { return a.get("Agent.total_env_steps").total_env_steps(); })
      .def_property_readonly("config", [](const PyAgent& a) { return a.facts().config(); });

  py::class_<PyRunner>(m, "PolicyRunner", "An exported policy, for inference without training code")
      .def(py::init([](const std::string& path) {
             return PyRunner{
                 load_any<std::unique_ptr<AnyRunner>>(registry, path, [&](const Entry& e) { return e.runner(path); })};
           }),
           py::arg("path"))
      .def(
          "act", [](PyRunner& r, const py::object& obs, const py::object& mask) { return r.r->act(obs, mask); },
          py::arg("obs"), py::arg("mask") = py::none(), "the policy mode, among the choices `mask` allows")
      .def_property_readonly("space", [](const PyRunner& r) { return r.r->space(); });
}

/// Defines the module over `Spaces...`, all made in this translation unit.
template <class... Spaces>
void define_module(py::module_& m) {
  define_module(m, entries<Spaces...>());
}

}  // namespace hympo_python
