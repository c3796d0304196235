// SPDX-License-Identifier: Apache-2.0
// Python values to hympo's and back: observations (a numeric array, or a dict / tuple of them,
// flattened as gymnasium does), gymnasium observation spaces' sizes, actions in hympo's
// (continuous, discrete) form or in the layout of an environment's declared action_space.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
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

/// How an environment's declared action_space (gymnasium's, read duck-typed) lays out hympo's
/// action: Box (the continuous dims), Discrete (one choice), MultiDiscrete, a Tuple or Dict of
/// Boxes and Discretes (hympo's discrete dims and continuous dims taken in the layout's order),
/// the parameterised Tuple(Discrete(K), Tuple(Box, ...)): the choice and every choice's
/// parameters, or gymnasium's OneOf((s_0, ...)): a choice of branch (hympo's categorical dim
/// first) and each branch's parameters, sent back as (branch, value). Without an action_space
/// (or an unrecognised one): (continuous, discrete).
struct ActionLayout {
  enum class Kind { pair, box, discrete, multi_discrete, tuple, dict, parameterised, one_of };
  struct Slot {
    bool discrete = false;
    int index = 0;                   // discrete dim, or first continuous dim
    int size = 1;                    // continuous dims of a Box, or discrete dims of a MultiDiscrete
    bool multi = false;              // a MultiDiscrete inside a Tuple or Dict (an int array)
    std::int64_t start = 0;          // a Discrete's start
    std::vector<py::ssize_t> shape;  // a Box's shape
    std::string key;                 // Dict key
  };
  Kind kind = Kind::pair;
  std::vector<Slot> slots;  // tuple / dict: one per element; parameterised: the Discrete, then the Boxes
  std::string text;         // the layout, for messages

  static bool has(const py::handle& h, const char* a) { return py::hasattr(h, a); }
  static bool is_discrete(const py::handle& h) { return has(h, "n") && !has(h, "spaces"); }
  static bool is_box(const py::handle& h) { return has(h, "shape") && has(h, "low") && has(h, "high") && !has(h, "n"); }
  static std::int64_t box_size(const py::handle& h, std::vector<py::ssize_t>& shape) {
    std::int64_t n = 1;
    for (auto d : py::reinterpret_borrow<py::tuple>(py::tuple(h.attr("shape")))) {
      shape.push_back(d.cast<py::ssize_t>());
      n *= d.cast<std::int64_t>();
    }
    return n;
  }

  /// What an action space asks of an agent: its continuous dims with their bounds, and the
  /// choices of each categorical dim, in the layout's order.
  struct Needs {
    int continuous = 0;
    std::vector<int> choices;
    std::vector<double> low, high;
  };

  /// The layout of env.action_space, checked against the agent's space (continuous dims, choices).
  static ActionLayout of(const py::handle& env, int continuous, const std::vector<int>& choices) {
    if (!has(env, "action_space")) return {};
    Needs n;
    ActionLayout l = read(env.attr("action_space"), n);
    if (l.kind == Kind::pair) return l;
    if (n.continuous != continuous || n.choices != choices)
      throw hympo::DimensionError("the environment's action_space " + l.text + " needs an agent with " +
                                  shape_text(n.continuous, n.choices) + "; this agent has " +
                                  shape_text(continuous, choices));
    return l;
  }

  /// The layout of a gymnasium action space (duck-typed) and what it needs of an agent (`n`);
  /// Kind::pair for an object that is not a space hympo maps.
  static ActionLayout read(const py::handle& sp, Needs& n) {
    ActionLayout l;
    int& nc = n.continuous;
    int nd = 0;
    std::vector<int>& ks = n.choices;
    std::ostringstream t;
    auto add = [&](const py::handle& h, const std::string& key) -> bool {
      Slot s;
      s.key = key;
      if (is_discrete(h)) {
        s.discrete = true;
        s.index = nd++;
        ks.push_back(h.attr("n").cast<int>());
        if (ks.back() < 2)
          throw hympo::ConfigError("the action space's Discrete(" + std::to_string(ks.back()) +
                                   ") has fewer than two choices (one choice is no decision)");
        if (has(h, "start")) s.start = h.attr("start").cast<std::int64_t>();
        t << "Discrete(" << ks.back() << ")";
      } else if (has(h, "nvec")) {
        s.discrete = s.multi = true;
        s.index = nd;
        s.size = 0;
        t << "MultiDiscrete(";
        for (auto k : py::array_t<std::int64_t, py::array::forcecast>::ensure(h.attr("nvec"))) {
          ks.push_back(k.cast<int>());
          t << (s.size ? "," : "") << ks.back();
          ++s.size;
          ++nd;
        }
        t << ")";
      } else if (is_box(h)) {
        s.index = nc;
        s.size = static_cast<int>(box_size(h, s.shape));
        nc += s.size;
        auto lo = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(h.attr("low"));
        auto hi = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(h.attr("high"));
        for (int i = 0; i < s.size; ++i) {
          const double a = lo.size() == 1 ? lo.data()[0] : lo.data()[i],
                       b = hi.size() == 1 ? hi.data()[0] : hi.data()[i];
          if (!std::isfinite(a) || !std::isfinite(b) || !(a < b))
            throw hympo::ConfigError("the action space's Box(" + std::to_string(s.size) + ") has bounds [" +
                                     hympo::detail::number_text(a) + ", " + hympo::detail::number_text(b) +
                                     "] in entry " + std::to_string(i) + "; hympo needs finite bounds, low < high");
          n.low.push_back(a);
          n.high.push_back(b);
        }
        t << "Box(" << s.size << ")";
      } else {
        return false;
      }
      l.slots.push_back(std::move(s));
      return true;
    };
    const std::string type = py::str(py::type::handle_of(sp).attr("__name__")).cast<std::string>();
    if (is_box(sp)) {
      l.kind = Kind::box;
      add(sp, "");
    } else if (is_discrete(sp)) {
      l.kind = Kind::discrete;
      add(sp, "");
    } else if (has(sp, "nvec")) {
      l.kind = Kind::multi_discrete;
      t << "MultiDiscrete(";
      for (auto k : py::array_t<std::int64_t, py::array::forcecast>::ensure(sp.attr("nvec"))) {
        Slot s;
        s.discrete = true;
        s.index = nd++;
        ks.push_back(k.cast<int>());
        l.slots.push_back(s);
        t << (nd > 1 ? "," : "") << ks.back();
      }
      t << ")";
    } else if (has(sp, "spaces") && type == "OneOf") {
      // OneOf((s_0, ..., s_{K-1})): a choice of branch and every branch's parameters (a PAMDP);
      // the environment receives (branch, that branch's value).
      l.kind = Kind::one_of;
      const auto branches = py::list(sp.attr("spaces"));
      Slot c;
      c.discrete = true;
      c.index = nd++;
      ks.push_back(static_cast<int>(branches.size()));
      if (ks.back() < 2) throw hympo::ConfigError("the action space OneOf has fewer than two branches");
      l.slots.push_back(c);
      t << "OneOf(";
      for (std::size_t i = 0; i < branches.size(); ++i) {
        t << (i ? ", " : "");
        if (!add(branches[i], "")) unknown(sp);
      }
      t << ")";
    } else if (has(sp, "spaces")) {
      const py::object parts = sp.attr("spaces");
      if (py::isinstance<py::dict>(parts) || has(parts, "items")) {
        l.kind = Kind::dict;
        t << "Dict(";
        bool first = true;
        for (auto kv : parts.attr("items")()) {
          auto p = py::reinterpret_borrow<py::tuple>(kv);
          t << (first ? "" : ", ") << py::str(p[0]).cast<std::string>() << ": ";
          first = false;
          if (!add(p[1], py::str(p[0]).cast<std::string>())) unknown(sp);
        }
        t << ")";
      } else {
        const auto elems = py::list(parts);
        // Tuple(Discrete(K), Tuple(Box, ...)): the parameterised layout.
        if (elems.size() == 2 && is_discrete(elems[0]) && has(elems[1], "spaces")) {
          l.kind = Kind::parameterised;
          t << "Tuple(";
          add(elems[0], "");
          t << ", Tuple(";
          bool first = true;
          for (auto b : py::list(elems[1].attr("spaces"))) {
            t << (first ? "" : ", ");
            first = false;
            if (!is_box(b) || !add(b, "")) unknown(sp);
          }
          t << "))";
        } else {
          l.kind = Kind::tuple;
          t << "Tuple(";
          for (std::size_t i = 0; i < elems.size(); ++i) {
            t << (i ? ", " : "");
            if (!add(elems[i], "")) unknown(sp);
          }
          t << ")";
        }
      }
    } else {
      return l;  // not a space we know: the (continuous, discrete) pair
    }
    l.text = t.str();
    return l;
  }
  [[noreturn]] static void unknown(const py::handle& sp) {
    throw hympo::DimensionError("the environment's action_space " + py::repr(sp).cast<std::string>() +
                                " is not a layout hympo maps (Box, Discrete, MultiDiscrete, a Tuple or Dict of "
                                "them, Tuple(Discrete(K), Tuple(Box, ...)) or OneOf of Boxes and Discretes)");
  }

  template <class Sp>
  py::object make(const hympo::Action<Sp>& a) const {
    auto box = [&](const Slot& s) {
      py::array_t<double> v(s.shape.empty() ? std::vector<py::ssize_t>{s.size} : s.shape);
      double* p = v.mutable_data();
      for (int i = 0; i < s.size; ++i) p[i] = static_cast<double>(a.continuous(s.index + i));
      return py::object(std::move(v));
    };
    auto one = [&](const Slot& s) -> py::object {
      if (s.multi) {
        py::array_t<std::int64_t> v(static_cast<py::ssize_t>(s.size));
        for (int i = 0; i < s.size; ++i) v.mutable_at(i) = a.discrete[static_cast<std::size_t>(s.index + i)];
        return py::object(std::move(v));
      }
      if (s.discrete) return py::int_(a.discrete[static_cast<std::size_t>(s.index)] + s.start);
      return box(s);
    };
    switch (kind) {
      case Kind::pair:
        return action_to_python(a);
      case Kind::box:
      case Kind::discrete:
        return one(slots[0]);
      case Kind::multi_discrete: {
        py::array_t<std::int64_t> v(static_cast<py::ssize_t>(slots.size()));
        for (std::size_t i = 0; i < slots.size(); ++i) v.mutable_at(static_cast<py::ssize_t>(i)) = a.discrete[i];
        return py::object(std::move(v));
      }
      case Kind::tuple: {
        py::tuple t(slots.size());
        for (std::size_t i = 0; i < slots.size(); ++i) t[i] = one(slots[i]);
        return py::object(std::move(t));
      }
      case Kind::dict: {
        py::dict d;
        for (const auto& s : slots) d[py::str(s.key)] = one(s);
        return py::object(std::move(d));
      }
      case Kind::parameterised: {
        py::tuple params(slots.size() - 1);
        for (std::size_t i = 1; i < slots.size(); ++i) params[i - 1] = box(slots[i]);
        return py::make_tuple(one(slots[0]), params);
      }
      case Kind::one_of: {
        const int branch = a.discrete[static_cast<std::size_t>(slots[0].index)];
        return py::make_tuple(py::int_(branch), one(slots[1 + static_cast<std::size_t>(branch)]));
      }
    }
    return py::none();
  }
};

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
