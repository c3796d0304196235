// SPDX-License-Identifier: Apache-2.0
// Python values to hympo's and back: observations (a numeric array, or a dict / tuple of them,
// flattened as gymnasium does), gymnasium observation spaces' sizes, actions in hympo's
// (continuous, discrete) form (the layout of a declared action_space: action_layout.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "spaces.hpp"

namespace hympo_python {

/// A flat observation being gathered, with the field each range came from (for messages).
struct FlatObservation {
  std::vector<double> values;
  std::vector<std::pair<std::string, std::size_t>> fields;  // name, entries

  /// Appends `obs`: a numeric array (any shape, C order), or a dict (gymnasium's Dict space:
  /// its values in sorted key order, as gymnasium.spaces.flatten does) or a tuple of them (in
  /// order), recursively.
  void add(const py::handle& obs, const std::string& field, const std::string& where) {
    if (py::isinstance<py::dict>(obs) ||
        (!py::isinstance<py::array>(obs) && py::hasattr(obs, "items") && py::hasattr(obs, "keys"))) {
      std::vector<std::pair<std::string, py::object>> items;
      for (auto kv : py::reinterpret_borrow<py::object>(obs).attr("items")())
        items.emplace_back(py::str(kv.cast<py::tuple>()[0]).cast<std::string>(), kv.cast<py::tuple>()[1]);
      std::sort(items.begin(), items.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      if (items.empty()) throw hympo::EnvironmentError(where + ": the observation" + field + " is an empty dict");
      for (const auto& [k, v] : items) add(v, field + "['" + k + "']", where);
      return;
    }
    if (py::isinstance<py::tuple>(obs)) {
      const auto t = py::reinterpret_borrow<py::tuple>(obs);
      bool nested = false;
      for (auto e : t)
        nested = nested || py::isinstance<py::dict>(e) || py::isinstance<py::tuple>(e) ||
                 py::isinstance<py::array>(e) || py::isinstance<py::list>(e);
      if (nested) {
        for (std::size_t i = 0; i < t.size(); ++i) add(t[i], field + "[" + std::to_string(i) + "]", where);
        return;
      }
    }
    py::array_t<double, py::array::c_style | py::array::forcecast> a;
    try {
      a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obs);
    } catch (const py::error_already_set&) {
    }
    if (!a)
      throw hympo::EnvironmentError(where + ": the observation" + field +
                                    " is not a numeric array: " + py::repr(obs).cast<std::string>());
    const double* p = a.data();
    for (py::ssize_t i = 0; i < a.size(); ++i)
      if (!std::isfinite(p[i]))
        throw hympo::EnvironmentError(where + ": observation" + field + "[" + std::to_string(i) +
                                      "] = " + std::to_string(p[i]) + " is not finite");
    values.insert(values.end(), p, p + a.size());
    fields.emplace_back(field, static_cast<std::size_t>(a.size()));
  }
};

/// The observation as hympo's flat vector: a numeric array, or a dict / tuple of them (see
/// FlatObservation). A wrong size names every field's entries; a NaN or inf names its field.
inline hympo::VectorX observation_from(const py::handle& obs, hympo::Index dims, const std::string& where) {
  FlatObservation f;
  f.add(obs, "", where);
  if (static_cast<hympo::Index>(f.values.size()) != dims) {
    std::string parts;
    if (f.fields.size() > 1 || !f.fields.front().first.empty()) {
      for (const auto& [name, n] : f.fields) parts += (parts.empty() ? " (" : ", ") + name + ": " + std::to_string(n);
      parts += ")";
    }
    throw hympo::DimensionError(where + ": the observation has " + std::to_string(f.values.size()) + " entries" +
                                parts + "; expected " + std::to_string(dims) + " (obs_dims)");
  }
  hympo::VectorX v(dims);
  for (hympo::Index i = 0; i < dims; ++i) v(i) = static_cast<Scalar>(f.values[static_cast<std::size_t>(i)]);
  return v;
}

/// obs_dims for a gymnasium observation space, duck-typed: a Box's size, or the sum over a
/// Dict's or Tuple's spaces (what observation_from flattens).
inline hympo::Index observation_dims_of(const py::handle& space) {
  if (py::hasattr(space, "spaces")) {
    py::object sp = space.attr("spaces");
    hympo::Index n = 0;
    if (py::hasattr(sp, "values") && !py::isinstance<py::tuple>(sp) && !py::isinstance<py::list>(sp)) {
      for (auto v : sp.attr("values")()) n += observation_dims_of(v);
    } else {
      for (auto v : sp) n += observation_dims_of(v);
    }
    return n;
  }
  if (py::hasattr(space, "shape") && !space.attr("shape").is_none() && !py::hasattr(space, "n")) {
    hympo::Index n = 1;
    for (auto d : space.attr("shape")) n *= d.cast<hympo::Index>();
    return n;
  }
  throw hympo::ConfigError("observation_dims: " + py::repr(space).cast<std::string>() +
                           " is not a Box, Dict or Tuple of them (one-hot a Discrete observation first)");
}

template <class Sp>
py::tuple action_to_python(const hympo::Action<Sp>& a) {
  const auto nc = static_cast<py::ssize_t>(a.continuous.size()), nd = static_cast<py::ssize_t>(a.discrete.size());
  py::array_t<double> c(nc);
  for (py::ssize_t i = 0; i < nc; ++i) c.mutable_at(i) = static_cast<double>(a.continuous(i));
  py::array_t<std::int64_t> d(nd);
  for (py::ssize_t i = 0; i < nd; ++i) d.mutable_at(i) = a.discrete[static_cast<std::size_t>(i)];
  return py::make_tuple(c, d);
}

template <class Sp>
hympo::Action<Sp> action_from_python(const py::handle& action) {
  hympo::Action<Sp> a;
  if (!py::isinstance<py::tuple>(action) || py::len(action) != 2)
    throw py::type_error("step: the action must be the tuple (continuous array, discrete array)");
  auto t = py::reinterpret_borrow<py::tuple>(action);
  auto c = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(t[0]);
  auto d = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(t[1]);
  if (!c || c.size() != Sp::continuous_dims || !d || d.size() != Sp::discrete_dims)
    throw hympo::DimensionError("step: the action needs " + std::to_string(Sp::continuous_dims) + " continuous and " +
                                std::to_string(Sp::discrete_dims) + " discrete entries");
  for (int i = 0; i < Sp::continuous_dims; ++i) a.continuous(i) = static_cast<Scalar>(c.data()[i]);
  for (int i = 0; i < Sp::discrete_dims; ++i) {
    const auto k = d.data()[i];
    if (k < 0 || k >= Sp::choices[static_cast<std::size_t>(i)])
      throw hympo::DimensionError("step: discrete[" + std::to_string(i) + "] = " + std::to_string(k) +
                                  " is outside [0, " + std::to_string(Sp::choices[static_cast<std::size_t>(i)]) + ")");
    a.discrete[static_cast<std::size_t>(i)] = static_cast<int>(k);
  }
  return a;
}

inline py::array_t<double> to_numpy(const hympo::VectorX& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  for (hympo::Index i = 0; i < v.size(); ++i) a.mutable_at(i) = static_cast<double>(v(i));
  return a;
}

}  // namespace hympo_python
