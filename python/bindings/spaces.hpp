// SPDX-License-Identifier: Apache-2.0
// The Python module's action spaces: Space<C, K...> (C continuous dims, categorical dims of K
// choices), their choices and their text in messages; the names every bindings header uses.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <hympo/hympo.hpp>

#include <string>
#include <vector>

namespace hympo_python {

namespace py = pybind11;
using hympo::Scalar;

/// HybridSpace<Continuous<C>, Categorical<K>...> (no continuous part when C is 0).
template <int C, int... K>
struct SpaceOf {
  using type = hympo::HybridSpace<hympo::Continuous<C>, hympo::Categorical<K>...>;
};
template <int... K>
struct SpaceOf<0, K...> {
  static_assert(sizeof...(K) > 0, "a space needs a continuous or a categorical part");
  using type = hympo::HybridSpace<hympo::Categorical<K>...>;
};
template <int C, int... K>
using Space = typename SpaceOf<C, K...>::type;

template <class Sp>
std::vector<int> choices_of() {
  if constexpr (hympo::is_dynamic_space<Sp>)
    return {};
  else
    return std::vector<int>(Sp::choices.begin(), Sp::choices.end());
}
inline std::string shape_text(int continuous, const std::vector<int>& choices) {
  std::string s = "continuous=" + std::to_string(continuous) + ", choices=[";
  for (std::size_t i = 0; i < choices.size(); ++i) s += (i ? ", " : "") + std::to_string(choices[i]);
  return s + "]";
}

}  // namespace hympo_python
