// SPDX-License-Identifier: Apache-2.0
// ActionLayout: how a gymnasium action space (read duck-typed) maps onto hympo's continuous and
// categorical dims, what it asks of an agent, and hympo's action back in the space's structure.
#pragma once

#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "conversions.hpp"

namespace hympo_python {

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

}  // namespace hympo_python
