/// @file task.hpp
/// The `RobotTask` concept: a task on a robot, independent of how the robot is reached.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

#include <chrono>
#include <concepts>
#include <cstdint>

#include "hympo/core/types.hpp"
#include "hympo/env/env.hpp"
#include "hympo/hw/adapter.hpp"
#include "hympo/hw/safety.hpp"
#include "hympo/spaces/action.hpp"
#include "hympo/spaces/concepts.hpp"

namespace hympo::hw {

/// A task on a robot: what the agent sees, what it is rewarded for, when an episode ends and
/// how an action becomes a command. The same task type can run on a simulated robot and a
/// real one.
///
///   struct MyTask {
///     using action_space = hympo::HybridSpace<...>;
///     hympo::EnvSpec spec() const;                        // observation size, action bounds
///     hympo::hw::SafetyLimits limits() const;             // sensor and command limits
///     std::chrono::nanoseconds control_period() const;    // e.g. 10 ms for 100 Hz
///     std::int64_t episode_steps() const;                 // time limit (discount 1 at the cut)
///     void observe(const hympo::hw::Sensors&, hympo::VectorX& observation) const;
///     double reward(const hympo::hw::Sensors&) const;     // of the transition into these sensors
///     bool terminal(const hympo::hw::Sensors&) const;     // a true terminal (discount 0)
///     void command(const hympo::Action<action_space>&, const hympo::hw::Sensors&, Eigen::VectorXd& command) const;
///   };
template <class T>
concept RobotTask = requires {
  typename T::action_space;
}
&&ActionSpace<typename T::action_space>&& requires(const T& t, const Sensors& s, VectorX& obs, Eigen::VectorXd& command,
                                                   const Action<typename T::action_space>& a) {
  { t.spec() } -> std::convertible_to<EnvSpec>;
  { t.limits() } -> std::convertible_to<SafetyLimits>;
  { t.control_period() } -> std::convertible_to<std::chrono::nanoseconds>;
  { t.episode_steps() } -> std::convertible_to<std::int64_t>;
  t.observe(s, obs);
  { t.reward(s) } -> std::convertible_to<double>;
  { t.terminal(s) } -> std::convertible_to<bool>;
  t.command(a, s, command);
};

}  // namespace hympo::hw
