// SPDX-License-Identifier: Apache-2.0
// The agent and the policy runner behind the Python classes, for one space: AgentImpl<Sp> and
// RunnerImpl<Sp> behind the space-independent AnyAgent and AnyRunner, so that the module's
// classes serve every space it was built with.
#pragma once

#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "callbacks.hpp"

namespace hympo_python {

struct AnyAgent {
  virtual ~AnyAgent() = default;
  virtual hympo::TrainResult train(py::object env, py::object eval_env, std::int64_t steps,
                                   const hympo::TrainOptions& o, py::object callback) = 0;
  virtual double evaluate(py::object env, int episodes) = 0;
  virtual py::tuple act(const py::object& obs, const py::object& mask) = 0;
  virtual void save(const std::string& path) const = 0;
  virtual void export_policy(const std::string& path) const = 0;
  virtual const hympo::EnvSpec& spec() const = 0;
  virtual const hympo::AgentConfig& config() const = 0;
  virtual std::string space() const = 0;
  virtual std::int64_t total_env_steps() const = 0;
};

/// Re-raises what Python raised inside training (unchanged), else `cpp`.
[[noreturn]] inline void rethrow(PyErrorSlot& slot, std::exception_ptr cpp) {
  if (slot.error) {
    auto e = slot.error;
    slot.error = nullptr;
    std::rethrow_exception(e);
  }
  std::rethrow_exception(cpp);
}

/// act() for one observation or a batch (n, dims); `mask_in` (None, or one mask per observation:
/// shape (logits,) or (n, logits), nonzero valid) restricts each observation's choices.
template <class Sp>
py::tuple act_batch(const py::object& obs_in, const py::object& mask_in, hympo::Index dims,
                    const hympo::SpaceShape& shape,
                    const std::function<hympo::Action<Sp>(const hympo::VectorX&, const ChoiceMask*)>& act) {
  const py::ssize_t nc = shape.continuous(), nd = shape.discrete(), nl = shape.logits();
  py::array_t<std::int64_t, py::array::c_style | py::array::forcecast> masks;
  if (!mask_in.is_none()) {
    masks = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(mask_in);
    if (!masks || masks.ndim() < 1 || masks.ndim() > 2 || masks.shape(masks.ndim() - 1) != nl)
      throw hympo::DimensionError("act: the mask must have shape (" + std::to_string(nl) + ",) or (n, " +
                                  std::to_string(nl) + "): one entry per choice of each categorical dimension");
  }
  ChoiceMask m(nl);
  auto mask_of = [&](py::ssize_t i) -> const ChoiceMask* {
    if (!masks) return nullptr;
    const py::ssize_t row = masks.ndim() == 1 ? 0 : i;
    if (masks.ndim() == 2 && masks.shape(0) <= i) throw hympo::DimensionError("act: fewer masks than observations");
    for (py::ssize_t j = 0; j < nl; ++j) m(j) = masks.data()[row * nl + j] != 0 ? 1 : 0;
    return &m;
  };
  if (py::isinstance<py::dict>(obs_in)) {
    // One structured observation (a dict of arrays), flattened as in training.
    return action_to_python<Sp>(act(observation_from(obs_in, dims, "act"), mask_of(0)));
  }
  auto obs = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obs_in);
  if (!obs) throw py::type_error("act: the observation is not a numeric array");
  const bool single = obs.ndim() == 1;
  if (!(obs.ndim() == 1 || obs.ndim() == 2) || obs.shape(obs.ndim() - 1) != dims)
    throw hympo::DimensionError("act: observations must have shape (" + std::to_string(dims) + ",) or (n, " +
                                std::to_string(dims) + ")");
  const py::ssize_t n = single ? 1 : obs.shape(0);
  py::array_t<double> c(single ? std::vector<py::ssize_t>{nc} : std::vector<py::ssize_t>{n, nc});
  py::array_t<std::int64_t> d(single ? std::vector<py::ssize_t>{nd} : std::vector<py::ssize_t>{n, nd});
  double* cp = c.mutable_data();
  std::int64_t* dp = d.mutable_data();
  hympo::VectorX x(dims);
  for (py::ssize_t i = 0; i < n; ++i) {
    for (hympo::Index j = 0; j < dims; ++j) x(j) = static_cast<Scalar>(obs.data()[i * dims + j]);
    const auto a = act(x, mask_of(i));
    for (py::ssize_t j = 0; j < nc; ++j) cp[i * nc + j] = static_cast<double>(a.continuous(j));
    for (py::ssize_t j = 0; j < nd; ++j) dp[i * nd + j] = a.discrete[static_cast<std::size_t>(j)];
  }
  return py::make_tuple(c, d);
}

template <class Sp>
class AgentImpl final : public AnyAgent {
 public:
  AgentImpl(const hympo::EnvSpec& spec, const hympo::AgentConfig& cfg, std::uint64_t seed)
      : agent_(spec, cfg, seed), shape_(hympo::shape_value(agent_.learner().shape())) {}
  explicit AgentImpl(hympo::Agent<PyEnv<Sp>>&& a)
      : agent_(std::move(a)), shape_(hympo::shape_value(agent_.learner().shape())) {}

  hympo::TrainResult train(py::object env, py::object eval_env, std::int64_t steps, const hympo::TrainOptions& o,
                           py::object callback) override {
    // One object for both would have evaluations reset the training episode mid-way.
    if (!eval_env.is_none() && eval_env.is(env))
      throw hympo::ConfigError("Agent.train: eval_env is the training env itself; pass a second environment object");
    auto slot = std::make_shared<PyErrorSlot>();
    PyEnv<Sp> e(std::move(env), agent_.spec(), slot);
    std::optional<PyEnv<Sp>> ev;
    hympo::TrainOptions opts = o;
    if (!eval_env.is_none()) {
      ev.emplace(std::move(eval_env), agent_.spec(), slot);
    } else {
      opts.eval_every = 0;  // no second environment: no periodic evaluation
    }
    agent_.set_options(opts);
    PyCallback cb{std::move(callback), slot};
    std::exception_ptr failed;
    hympo::TrainResult r;
    {
      py::gil_scoped_release nogil;
      try {
        r = ev ? agent_.train(e, *ev, steps, cb) : agent_.train(e, steps, cb);
      } catch (...) {
        failed = std::current_exception();
      }
    }
    if (failed) rethrow(*slot, failed);
    return r;
  }

  double evaluate(py::object env, int episodes) override {
    if (episodes < 1) throw hympo::ConfigError("evaluate: episodes = " + std::to_string(episodes) + "; allowed >= 1");
    auto slot = std::make_shared<PyErrorSlot>();
    PyEnv<Sp> e(std::move(env), agent_.spec(), slot);
    std::exception_ptr failed;
    double r = 0;
    {
      py::gil_scoped_release nogil;
      try {
        r = agent_.evaluate(e, episodes);
      } catch (...) {
        failed = std::current_exception();
      }
    }
    if (failed) rethrow(*slot, failed);
    return r;
  }

  py::tuple act(const py::object& obs, const py::object& mask) override {
    return act_batch<Sp>(
        obs, mask, agent_.spec().observation_dims, shape_,
        [&](const hympo::VectorX& x, const ChoiceMask* m) { return m ? agent_.act(x, *m) : agent_.act(x); });
  }
  void save(const std::string& path) const override {
    // From a callback of a threaded train, save() parks the actor thread, which may be waiting
    // for the GIL inside the environment's step: release it while saving.
    py::gil_scoped_release nogil;
    agent_.save(path);
  }
  void export_policy(const std::string& path) const override { agent_.export_policy(path); }
  const hympo::EnvSpec& spec() const override { return agent_.spec(); }
  const hympo::AgentConfig& config() const override { return agent_.config(); }
  std::string space() const override { return agent_.learner().shape().signature(); }
  std::int64_t total_env_steps() const override { return agent_.total_env_steps(); }

 private:
  hympo::Agent<PyEnv<Sp>> agent_;
  hympo::SpaceShape shape_;  ///< the agent's, as values (act() needs it per call)
};

struct AnyRunner {
  virtual ~AnyRunner() = default;
  virtual py::tuple act(const py::object& obs, const py::object& mask) = 0;
  virtual std::string space() const = 0;
};
template <class Sp>
class RunnerImpl final : public AnyRunner {
 public:
  explicit RunnerImpl(const std::string& path)
      : runner_(hympo::PolicyRunner<Sp>::load(path)), shape_(hympo::shape_value(runner_.shape())) {}
  py::tuple act(const py::object& obs, const py::object& mask) override {
    return act_batch<Sp>(obs, mask, runner_.spec().observation_dims, shape_,
                         [&](const hympo::VectorX& x, const ChoiceMask* m) -> hympo::Action<Sp> {
                           return m ? runner_.act(x, *m) : runner_.act(x);
                         });
  }
  std::string space() const override { return runner_.shape().signature(); }

 private:
  hympo::PolicyRunner<Sp> runner_;
  hympo::SpaceShape shape_;
};

}  // namespace hympo_python
