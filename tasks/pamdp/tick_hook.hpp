// SPDX-License-Identifier: Apache-2.0
// TickHook: an observer that a PAMDP simulator calls after each of its ticks (a parameterised
// action lasts many), so that a recording (tasks/pamdp/recording.hpp) shows the motion within
// an action and not only where each one ended. Empty, it costs one test per tick. Copying a
// simulator does not copy its hook: the copies a search simulates (goal_search.hpp) stay
// unobserved.
#pragma once

#include <functional>

namespace pamdp_support {

struct TickHook {
  std::function<void()> f;

  TickHook() = default;
  TickHook(const TickHook&) noexcept {}
  TickHook& operator=(const TickHook&) noexcept { return *this; }
  ~TickHook() = default;
  void operator()() const {
    if (f) f();
  }
};

}  // namespace pamdp_support
