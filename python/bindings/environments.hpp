// SPDX-License-Identifier: Apache-2.0
// Environments from Python: a Python object with gymnasium's reset/step as a hympo environment
// (PyEnv, which takes the GIL for each call), and hympo's C++ environments bound as Python
// classes (bind_native) that training steps in C++ directly.
#pragma once

#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "action_layout.hpp"
#include "masks.hpp"

namespace hympo_python {

/// What a Python call inside training raised: kept to be re-raised unchanged after train().
struct PyErrorSlot {
  std::exception_ptr error;
};

/// A C++ environment behind a Python object (hympo.envs.*): given to Agent.train or evaluate,
/// it is stepped in C++ directly (no GIL, no conversion), so a run gives the C++ program's bits.
template <class Sp>
struct NativeHooks {
  std::function<hympo::EnvSpec()> spec;
  std::function<hympo::TimeStep(hympo::Rng&)> reset;
  std::function<hympo::TimeStep(const hympo::Action<Sp>&)> step;
};
/// The C++ environment types bound for space Sp: each probe fills the hooks when the object is one.
template <class Sp>
std::vector<std::function<bool(py::handle, NativeHooks<Sp>&)>>& native_probes() {
  static std::vector<std::function<bool(py::handle, NativeHooks<Sp>&)>> probes;
  return probes;
}

/// gymnasium's API: reset(seed=...) -> (obs, info); step(action) -> (obs, reward, terminated,
/// truncated, info), the action as (continuous float64 array, discrete int64 array), or in the
/// layout of the environment's declared action_space (ActionLayout).
/// `terminated` ends the episode with discount 0, `truncated` with discount 1. Action masks
/// (SB3-contrib's convention): info["action_mask"] of reset() and step(), else the
/// environment's action_masks() method after each, flat or structured (masks.hpp). Not copyable
/// (a copy would share the Python object): periodic evaluation needs an eval_env.
template <class Sp>
class PyEnv {
 public:
  using action_space = Sp;
  PyEnv(py::object env, hympo::EnvSpec spec, std::shared_ptr<PyErrorSlot> slot)
      : env_(std::move(env)), spec_(std::move(spec)), slot_(std::move(slot)) {
    for (const auto& probe : native_probes<Sp>())
      if (probe(env_, native_)) {
        native = true;
        break;
      }
    if constexpr (hympo::is_dynamic_space<Sp>) {
      // On the run-time-sized space any C++ environment is stepped directly: its shape must be
      // the agent's.
      if (native) {
        const hympo::EnvSpec n = native_.spec();
        if (n.action_low.size() != spec_.action_low.size() || n.action_choices != spec_.action_choices)
          throw hympo::DimensionError("the C++ environment " + n.name + " has the action space " +
                                      shape_text(static_cast<int>(n.action_low.size()), n.action_choices) +
                                      "; this agent has " +
                                      shape_text(static_cast<int>(spec_.action_low.size()), spec_.action_choices));
      }
    }
    if (!native) {
      const hympo::SpaceShape shape = hympo::shape_value(hympo::space_shape<Sp>(spec_));
      choices_.assign(shape.choice_list().begin(), shape.choice_list().end());
      layout_ = ActionLayout::of(env_, shape.continuous(), choices_);
      masks_method_ = py::hasattr(env_, "action_masks");
    }
  }
  PyEnv(const PyEnv&) = delete;
  PyEnv& operator=(const PyEnv&) = delete;
  PyEnv(PyEnv&&) = default;
  ~PyEnv() {
    py::gil_scoped_acquire gil;
    env_ = py::object();
  }

  hympo::EnvSpec spec() const { return native ? native_.spec() : spec_; }

  hympo::TimeStep reset(hympo::Rng& rng) {
    if (native) return native_.reset(rng);
    const auto seed = static_cast<std::int64_t>(rng.uniform_int(std::uint64_t{1} << 31));
    py::gil_scoped_acquire gil;
    return guarded("reset", [&] {
      py::object out = env_.attr("reset")(py::arg("seed") = seed);
      py::handle obs = out, info = py::none();
      if (py::isinstance<py::tuple>(out)) {
        auto t = out.cast<py::tuple>();
        if (t.size() != 2)
          throw hympo::EnvironmentError(spec_.name + ": reset() must return (obs, info), got a tuple of " +
                                        std::to_string(t.size()));
        obs = t[0];
        info = t[1];
      }
      hympo::TimeStep ts;
      ts.type = hympo::StepType::first;
      ts.observation = observation_from(obs, spec_.observation_dims, spec_.name + ": reset()");
      ts.action_mask = read_mask(info, "reset()");
      return ts;
    });
  }

  hympo::TimeStep step(const hympo::Action<Sp>& a) {
    if (native) return native_.step(a);
    py::gil_scoped_acquire gil;
    return guarded("step", [&] {
      py::object out = env_.attr("step")(layout_.make(a));
      if (!py::isinstance<py::tuple>(out) || py::len(out) != 5)
        throw hympo::EnvironmentError(spec_.name +
                                      ": step() must return (obs, reward, terminated, truncated, info), got " +
                                      py::repr(out).cast<std::string>());
      auto t = out.cast<py::tuple>();
      hympo::TimeStep ts;
      ts.observation = observation_from(t[0], spec_.observation_dims, spec_.name + ": step()");
      double r = 0;
      try {
        r = t[1].cast<double>();
      } catch (const py::cast_error&) {
        throw hympo::EnvironmentError(
            spec_.name + ": step() returned a reward that is not a number: " + py::repr(t[1]).cast<std::string>());
      }
      if (!std::isfinite(r))
        throw hympo::EnvironmentError(spec_.name + ": step() returned reward " + std::to_string(r));
      const bool terminated = py::bool_(t[2]), truncated = py::bool_(t[3]);
      ts.reward = r;
      ts.discount = terminated ? 0.0 : 1.0;
      ts.type = terminated || truncated ? hympo::StepType::last : hympo::StepType::mid;
      ts.action_mask = read_mask(t[4], "step()");
      return ts;
    });
  }

 private:
  // The mask of the observation just returned: info["action_mask"], else action_masks().
  ChoiceMask read_mask(const py::handle& info, const char* call) {
    if (py::isinstance<py::dict>(info)) {
      const auto d = py::reinterpret_borrow<py::dict>(info);
      if (d.contains("action_mask"))
        return mask_from_python(d["action_mask"], layout_, choices_,
                                spec_.name + ": " + call + " info[\"action_mask\"]");
    }
    if (masks_method_)
      return mask_from_python(env_.attr("action_masks")(), layout_, choices_, spec_.name + ": action_masks()");
    return {};
  }

  // A Python exception is kept for train() to re-raise, and ends training as a C++ error.
  template <class F>
  hympo::TimeStep guarded(const char* call, F&& f) {
    try {
      return f();
    } catch (py::error_already_set& e) {
      const std::string what = e.what();
      slot_->error = std::current_exception();
      throw hympo::EnvironmentError(spec_.name + ": " + call + "() raised " + what);
    }
  }

  py::object env_;
  hympo::EnvSpec spec_;
  std::shared_ptr<PyErrorSlot> slot_;
  NativeHooks<Sp> native_;
  ActionLayout layout_;
  std::vector<int> choices_;
  bool masks_method_ = false;

 public:
  bool native = false;  ///< a C++ environment (hympo.envs.*), stepped directly
};

/// A C++ environment's info dict: its action mask, when the time step has one.
inline py::dict info_of(const hympo::TimeStep& ts) {
  py::dict info;
  if (ts.action_mask.size() > 0) {
    py::array_t<bool> m(ts.action_mask.size());
    for (hympo::Index i = 0; i < ts.action_mask.size(); ++i) m.mutable_at(i) = ts.action_mask(i) != 0;
    info["action_mask"] = m;
  }
  return info;
}

/// A C++ environment with its own random stream (seeded by reset(seed=...)).
template <class Env>
struct Native {
  Env env{};
  hympo::Rng rng{0};
};

/// Binds C++ environment Env as Python class `name` in `m`, with gymnasium's API, and lets
/// Agent.train / evaluate step it in C++.
template <class Env>
void bind_native(py::module_& m, const char* name, const char* doc) {
  using Sp = typename Env::action_space;
  py::class_<Native<Env>>(m, name, doc)
      .def(py::init<>())
      .def(
          "reset",
          [](Native<Env>& n, std::optional<std::uint64_t> seed) {
            if (seed) n.rng = hympo::Rng(*seed);
            const hympo::TimeStep ts = n.env.reset(n.rng);
            return py::make_tuple(to_numpy(ts.observation), info_of(ts));
          },
          py::arg("seed") = py::none())
      .def(
          "step",
          [](Native<Env>& n, const py::object& action) {
            const hympo::TimeStep ts = n.env.step(action_from_python<Sp>(action));
            const bool end = ts.last(), terminated = end && ts.discount == 0.0;
            return py::make_tuple(to_numpy(ts.observation), ts.reward, terminated, end && !terminated, info_of(ts));
          },
          py::arg("action"))
      .def_property_readonly("name", [](const Native<Env>& n) { return n.env.spec().name; })
      .def_property_readonly("obs_dims", [](const Native<Env>& n) { return n.env.spec().observation_dims; })
      .def_property_readonly("continuous", [](const Native<Env>&) { return Sp::continuous_dims; })
      .def_property_readonly("choices", [](const Native<Env>&) { return choices_of<Sp>(); })
      .def_property_readonly("low", [](const Native<Env>& n) { return to_numpy(n.env.spec().action_low); })
      .def_property_readonly("high", [](const Native<Env>& n) { return to_numpy(n.env.spec().action_high); });
  native_probes<Sp>().push_back([](py::handle h, NativeHooks<Sp>& k) {
    if (!py::isinstance<Native<Env>>(h)) return false;
    Native<Env>* n = h.cast<Native<Env>*>();  // kept alive by the PyEnv's reference
    k.spec = [n] { return hympo::EnvSpec(n->env.spec()); };
    k.reset = [n](hympo::Rng& r) { return n->env.reset(r); };
    k.step = [n](const hympo::Action<Sp>& a) { return n->env.step(a); };
    return true;
  });
  // The same environment under the run-time-sized space (a module without Sp compiled): the
  // action converted to Sp's, the same bits (the shape is checked when the PyEnv is made).
  native_probes<hympo::DynamicSpace>().push_back([](py::handle h, NativeHooks<hympo::DynamicSpace>& k) {
    if (!py::isinstance<Native<Env>>(h)) return false;
    Native<Env>* n = h.cast<Native<Env>*>();
    k.spec = [n] {
      hympo::EnvSpec s(n->env.spec());
      s.action_choices = choices_of<Sp>();
      return s;
    };
    k.reset = [n](hympo::Rng& r) { return n->env.reset(r); };
    k.step = [n](const hympo::Action<hympo::DynamicSpace>& a) {
      hympo::Action<Sp> b;
      if constexpr (Sp::continuous_dims > 0) b.continuous = a.continuous;
      for (std::size_t j = 0; j < static_cast<std::size_t>(Sp::discrete_dims); ++j) b.discrete[j] = a.discrete[j];
      return n->env.step(b);
    };
    return true;
  });
}

}  // namespace hympo_python
