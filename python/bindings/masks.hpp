// SPDX-License-Identifier: Apache-2.0
// Action masks from Python: SB3-contrib's convention (info["action_mask"], or an
// action_masks() method of the environment) read into hympo's ChoiceMask, flat or in the
// structure of the action space (gymnasium's sample(mask=...) convention).
#pragma once

#include <string>
#include <vector>

#include "action_layout.hpp"

namespace hympo_python {

using hympo::ChoiceMask;

/// A mask for an action space of layout `l` with categorical `choices`, from `m`:
/// - flat: one entry per choice of every categorical dimension in the layout's order (a
///   MultiDiscrete's dimensions in order; a OneOf's or parameterised Tuple's branch choice),
///   truthy valid, as SB3-contrib's MaskablePPO takes it;
/// - or, for a Tuple or Dict action space, a tuple or dict of per-element masks (None or a
///   missing key: every choice valid; a Box element's entry is ignored), a MultiDiscrete's as a
///   flat array or a tuple of per-dimension arrays, as gymnasium's space.sample(mask=...).
/// None gives an empty mask (every choice valid). `who` starts the error messages.
inline ChoiceMask mask_from_python(const py::handle& m, const ActionLayout& l, const std::vector<int>& choices,
                                   const std::string& who) {
  ChoiceMask out;
  if (m.is_none()) return out;
  int logits = 0;
  for (int k : choices) logits += k;
  std::vector<std::uint8_t> v;
  v.reserve(static_cast<std::size_t>(logits));
  auto flat = [&](const py::handle& h, const std::string& part) {
    py::array_t<double, py::array::c_style | py::array::forcecast> a;
    try {
      a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(h);
    } catch (const py::error_already_set&) {
    }
    if (!a) throw hympo::EnvironmentError(who + ": the action mask" + part + " is not an array of booleans");
    for (py::ssize_t i = 0; i < a.size(); ++i) v.push_back(a.data()[i] != 0 ? 1 : 0);
  };
  auto slot_part = [&](const ActionLayout::Slot& s, const py::handle& h, const std::string& part) {
    if (!s.discrete) return;  // a Box's entry carries no choice
    const int n = s.multi ? [&] {
      int k = 0;
      for (int i = 0; i < s.size; ++i) k += choices[static_cast<std::size_t>(s.index + i)];
      return k;
    }()
                          : choices[static_cast<std::size_t>(s.index)];
    if (h.is_none()) {
      v.insert(v.end(), static_cast<std::size_t>(n), 1);
      return;
    }
    if (s.multi && (py::isinstance<py::tuple>(h) || py::isinstance<py::list>(h))) {
      const auto parts = py::reinterpret_borrow<py::sequence>(h);
      for (std::size_t i = 0; i < parts.size(); ++i) flat(parts[i], part + "[" + std::to_string(i) + "]");
      return;
    }
    flat(h, part);
  };
  const bool structured_tuple =
      l.kind == ActionLayout::Kind::tuple && py::isinstance<py::tuple>(m) && py::len(m) == l.slots.size() && [&] {
        for (auto e : m)
          if (e.is_none() || py::isinstance<py::array>(e) || py::isinstance<py::list>(e) ||
              py::isinstance<py::tuple>(e))
            return true;
        return false;
      }();
  if (l.kind == ActionLayout::Kind::dict && (py::isinstance<py::dict>(m) || py::hasattr(m, "keys"))) {
    const auto d = py::reinterpret_borrow<py::object>(m);
    for (const auto& s : l.slots) {
      const py::object key = py::str(s.key);
      const py::object part = d.attr("__contains__")(key).cast<bool>() ? py::object(d[key]) : py::object(py::none());
      slot_part(s, part, "['" + s.key + "']");
    }
  } else if (structured_tuple) {
    for (std::size_t i = 0; i < l.slots.size(); ++i)
      slot_part(l.slots[i], py::reinterpret_borrow<py::tuple>(m)[i], "[" + std::to_string(i) + "]");
  } else if (l.kind == ActionLayout::Kind::multi_discrete &&
             (py::isinstance<py::tuple>(m) || py::isinstance<py::list>(m))) {
    // Per-dimension arrays, or a flat list: element by element gives both.
    const auto parts = py::reinterpret_borrow<py::sequence>(m);
    for (std::size_t i = 0; i < parts.size(); ++i) flat(parts[i], "[" + std::to_string(i) + "]");
  } else {
    flat(m, "");
  }
  if (static_cast<int>(v.size()) != logits) {
    throw hympo::EnvironmentError(who + ": the action mask has " + std::to_string(v.size()) +
                                  " entries, the action space's categorical choices are " +
                                  hympo::choice_layout_text(choices) +
                                  (l.text.empty() ? std::string() : " (" + l.text + ")"));
  }
  out.resize(logits);
  for (int i = 0; i < logits; ++i) out(i) = v[static_cast<std::size_t>(i)];
  return out;
}

}  // namespace hympo_python
