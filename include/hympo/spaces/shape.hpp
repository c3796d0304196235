/// @file shape.hpp
/// `SpaceShape`: an action space's sizes as values (continuous dimensions, the choices of each
/// categorical dimension, the logits' layout), and `ShapeOf<Space>`, what the learner's classes
/// hold to know their space's sizes: for a compile-time space an empty type whose members are
/// constant expressions (so a loop over a space's dimensions unrolls as before), for
/// `DynamicSpace` a `SpaceShape` given at construction. Code written against
/// `shape.continuous()`, `shape.discrete()`, `shape.choices(j)` and `shape.offset(j)` serves both.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <charconv>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

#include "hympo/core/error.hpp"
#include "hympo/core/types.hpp"
#include "hympo/spaces/concepts.hpp"
#include "hympo/spaces/hybrid.hpp"

namespace hympo {

/// Largest number of choices of one categorical dimension, and of categorical dimensions, that a
/// run-time shape accepts (a space's logits are one network head: these are far beyond any).
inline constexpr int max_shape_choices = 1 << 16;
inline constexpr int max_shape_dims = 1 << 12;

/// An action space's sizes, known at run time.
class SpaceShape {
 public:
  SpaceShape() = default;
  /// `continuous` dimensions and one categorical dimension per entry of `choices` (each >= 2).
  /// Throws ConfigError naming what is wrong: a negative count, a dimension with fewer than two
  /// choices, or no dimension at all.
  SpaceShape(int continuous, std::vector<int> choices) : continuous_(continuous), choices_(std::move(choices)) {
    if (continuous_ < 0 || continuous_ > max_shape_dims)
      detail::throw_invalid("SpaceShape", "continuous", continuous_, "[0, 4096]");
    if (choices_.size() > static_cast<std::size_t>(max_shape_dims))
      detail::throw_invalid("SpaceShape", "choices (dimensions)", static_cast<double>(choices_.size()), "[0, 4096]");
    offsets_.resize(choices_.size());
    for (std::size_t j = 0; j < choices_.size(); ++j) {
      if (choices_[j] < 2 || choices_[j] > max_shape_choices)
        detail::throw_invalid("SpaceShape", "choices[" + std::to_string(j) + "]", choices_[j],
                              "[2, 65536] (one choice is no decision)");
      offsets_[j] = logits_;
      logits_ += choices_[j];
    }
    if (continuous_ + discrete() == 0)
      throw ConfigError("SpaceShape: no dimension; allowed: at least one continuous or categorical dimension");
  }
  /// The shape of a compile-time space.
  template <StaticActionSpace Space>
  static SpaceShape of() {
    return SpaceShape(Space::continuous_dims, std::vector<int>(Space::choices.begin(), Space::choices.end()));
  }

  int continuous() const { return continuous_; }
  int discrete() const { return static_cast<int>(choices_.size()); }
  int logits() const { return logits_; }
  int choices(std::size_t j) const { return choices_[j]; }
  int offset(std::size_t j) const { return offsets_[j]; }
  std::span<const int> choice_list() const { return choices_; }
  std::span<const int> offsets() const { return offsets_; }
  /// Has it any dimension (a default-constructed shape has none)?
  bool empty() const { return continuous_ + discrete() == 0; }
  /// K_1 x ... x K_d, the joint discrete choices (1 without discrete dimensions), saturated at
  /// 2^62 (the exact E-step compares it with a limit).
  Index joint_choices() const {
    Index j = 1;
    for (int k : choices_) j = j > (Index{1} << 62) / k ? (Index{1} << 62) : j * k;
    return j;
  }
  /// "c4;d2,3", as space_signature<Space>() spells a compile-time space.
  std::string signature() const {
    std::string s = "c";
    s += std::to_string(continuous_);
    s += ";d";
    for (std::size_t j = 0; j < choices_.size(); ++j) {
      if (j) s += ',';
      s += std::to_string(choices_[j]);
    }
    return s;
  }
  /// The shape a signature spells ("c4;d2,3"); throws ConfigError for any other text.
  static SpaceShape parse(std::string_view sig) {
    const auto bad = [&] {
      return ConfigError("action space signature \"" + std::string(sig) +
                         "\" is invalid; allowed: c<continuous>;d<choices,...>, e.g. c4;d2,3");
    };
    auto number = [&](std::string_view& t) {
      int v = 0;
      const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
      if (r.ec != std::errc() || r.ptr == t.data()) throw bad();
      t.remove_prefix(static_cast<std::size_t>(r.ptr - t.data()));
      return v;
    };
    std::string_view t = sig;
    if (t.size() < 3 || t[0] != 'c') throw bad();
    t.remove_prefix(1);
    const int continuous = number(t);
    if (t.size() < 2 || t[0] != ';' || t[1] != 'd') throw bad();
    t.remove_prefix(2);
    std::vector<int> choices;
    while (!t.empty()) {
      if (!choices.empty()) {
        if (t[0] != ',') throw bad();
        t.remove_prefix(1);
      }
      choices.push_back(number(t));
      if (choices.size() > static_cast<std::size_t>(max_shape_dims)) throw bad();
    }
    SpaceShape s(continuous, std::move(choices));
    if (s.signature() != sig) throw bad();  // no leading zeros, signs or spaces
    return s;
  }
  friend bool operator==(const SpaceShape& a, const SpaceShape& b) {
    return a.continuous_ == b.continuous_ && a.choices_ == b.choices_;
  }

 private:
  int continuous_ = 0, logits_ = 0;
  std::vector<int> choices_, offsets_;
};

/// A compile-time space's shape: the same members as SpaceShape, each a constant expression.
template <StaticActionSpace Space>
struct StaticShape {
  StaticShape() = default;
  /// Accepts only its own space's shape (a run-time description of a compile-time space).
  explicit StaticShape(const SpaceShape& s) {
    if (!(s == SpaceShape::of<Space>()))
      throw DimensionError("action space: the run-time shape " + s.signature() + " is not this space's, " +
                           space_signature<Space>());
  }
  static constexpr int continuous() { return Space::continuous_dims; }
  static constexpr int discrete() { return Space::discrete_dims; }
  static constexpr int logits() { return Space::logits_dims; }
  static constexpr int choices(std::size_t j) { return Space::choices[j]; }
  static constexpr int offset(std::size_t j) { return logits_offsets<Space>[j]; }
  static constexpr std::span<const int> choice_list() { return Space::choices; }
  static constexpr std::span<const int> offsets() { return logits_offsets<Space>; }
  static constexpr bool empty() { return false; }
  static constexpr Index joint_choices() {
    Index j = 1;
    for (int k : Space::choices) j *= k;
    return j;
  }
  static std::string signature() { return space_signature<Space>(); }
  static SpaceShape value() { return SpaceShape::of<Space>(); }
};

namespace detail {
template <class Space>
struct shape_of {
  using type = StaticShape<Space>;
};
template <>
struct shape_of<DynamicSpace> {
  using type = SpaceShape;
};
}  // namespace detail

/// What a class templated on `Space` holds to know its sizes (see the file comment).
template <ActionSpace Space>
using ShapeOf = typename detail::shape_of<Space>::type;

/// The run-time value of a shape of either kind.
inline const SpaceShape& shape_value(const SpaceShape& s) { return s; }
template <StaticActionSpace Space>
SpaceShape shape_value(const StaticShape<Space>&) {
  return SpaceShape::of<Space>();
}

}  // namespace hympo
